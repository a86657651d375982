#pragma once
/// @file FuzzSupport.h
/// @brief What the libFuzzer targets share: the fuzzed bytes as a file (the readers take
/// paths), and the rule that only the core's documented errors may leave a reader.
#include "koopman/Error.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

namespace kwfuzz {

/// A folder of this process under /dev/shm (or the temp dir), made once.
inline const std::filesystem::path& scratch() {
    static const std::filesystem::path dir = [] {
        std::error_code ec;
        std::filesystem::path base = std::filesystem::exists("/dev/shm", ec)
                                         ? std::filesystem::path("/dev/shm")
                                         : std::filesystem::temp_directory_path();
        auto d = base / ("kw-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

/// Writes `bytes` to `file` (created or truncated).
inline void writeFile(const std::filesystem::path& file, std::string_view bytes) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

/// Runs `read`; the readers' documented failures (InputError for bad input, RefusedError
/// for a size they will not take) are the expected outcome of most inputs. Anything else —
/// another exception, a crash, a sanitizer report, a hang — is what the fuzzer looks for:
/// such an exception is rethrown and aborts the run with the input saved.
template <class Read>
int expectOnlyDocumentedErrors(Read&& read) {
    try {
        read();
    } catch (const koopman::InputError&) {
    } catch (const koopman::RefusedError&) {
    }
    return 0;
}

inline std::string_view asView(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

} // namespace kwfuzz
