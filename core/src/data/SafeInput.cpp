/// The caps and checks of docs/hardening.md: every reader of user files goes through these.
#include "koopman/data/SafeInput.h"

#include "koopman/Error.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace koopman {

namespace {

/// Length of the UTF-8 sequence starting at text[i], or 0 when the bytes there are not one.
std::size_t utf8Length(std::string_view text, std::size_t i) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    std::size_t n = 0;
    if (lead >= 0xC2 && lead <= 0xDF)
        n = 2;
    else if (lead >= 0xE0 && lead <= 0xEF)
        n = 3;
    else if (lead >= 0xF0 && lead <= 0xF4)
        n = 4;
    else
        return 0;
    if (i + n > text.size())
        return 0;
    for (std::size_t k = 1; k < n; ++k)
        if (byte(i + k) < 0x80 || byte(i + k) > 0xBF)
            return 0;
    // Overlong forms and surrogates are not UTF-8 either.
    if ((lead == 0xE0 && byte(i + 1) < 0xA0) || (lead == 0xED && byte(i + 1) > 0x9F) ||
        (lead == 0xF0 && byte(i + 1) < 0x90) || (lead == 0xF4 && byte(i + 1) > 0x8F))
        return 0;
    // C1 control characters (U+0080 … U+009F) steer some terminals: escaped like C0 ones.
    if (lead == 0xC2 && byte(i + 1) <= 0x9F)
        return 0;
    // Characters that break or reorder a line without looking like it: U+2028/U+2029 (line
    // and paragraph separators), the bidi marks and overrides U+200E/F, U+202A…U+202E,
    // U+2066…U+2069 (a name could reverse the rest of the message) and U+061C.
    if (lead == 0xE2 && byte(i + 1) == 0x80 &&
        (byte(i + 2) == 0x8E || byte(i + 2) == 0x8F ||
         (byte(i + 2) >= 0xA8 && byte(i + 2) <= 0xAE)))
        return 0;
    if (lead == 0xE2 && byte(i + 1) == 0x81 && byte(i + 2) >= 0xA6 && byte(i + 2) <= 0xA9)
        return 0;
    if (lead == 0xD8 && byte(i + 1) == 0x9C)
        return 0;
    return n;
}

void appendHex(std::string& out, unsigned char c) {
    static const char digits[] = "0123456789ABCDEF";
    out += "\\x";
    out += digits[c >> 4];
    out += digits[c & 0xF];
}

std::string describeFileType(const struct stat& st) {
    if (S_ISDIR(st.st_mode))
        return "a folder";
    if (S_ISFIFO(st.st_mode))
        return "a FIFO (named pipe)";
    if (S_ISCHR(st.st_mode))
        return "a character device";
    if (S_ISBLK(st.st_mode))
        return "a block device";
    if (S_ISSOCK(st.st_mode))
        return "a socket";
    return "not a plain file";
}

std::string bytesText(std::uintmax_t bytes) {
    if (bytes >= (std::uintmax_t(1) << 20) && bytes % (std::uintmax_t(1) << 20) == 0)
        return std::to_string(bytes >> 20) + " MiB";
    return std::to_string(bytes) + " bytes";
}

[[noreturn]] void refuseType(const std::string& display, const struct stat& st) {
    throw InputError(printable(display) + ": is " + describeFileType(st) +
                     ", not a regular file; only regular files are read");
}

[[noreturn]] void refuseSize(const std::string& display, std::uintmax_t size,
                             std::uintmax_t maxBytes) {
    throw InputError(printable(display) + ": is " + std::to_string(size) +
                     " bytes, more than the " + bytesText(maxBytes) +
                     " this workbench reads from such a file");
}

/// The first place in `text` that nests deeper than kMaxJsonDepth or holds a number that
/// overflows a double, as an InputError. A scan without recursion, so any depth is safe.
void prescanJson(const std::string& text, const std::string& display) {
    int depth = 0;
    std::size_t line = 1, column = 1;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i, ++column) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            column = 0;
            continue;
        }
        if (inString) {
            if (c == '\\')
                ++i, ++column;
            else if (c == '"')
                inString = false;
            continue;
        }
        if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth)
                throw InputError(printable(display) + ": line " + std::to_string(line) +
                                 ", column " + std::to_string(column) + ": JSON nested deeper " +
                                 "than " + std::to_string(kMaxJsonDepth) +
                                 " levels; refused (docs/hardening.md)");
        } else if (c == ']' || c == '}') {
            depth -= 1;
        } else if (c == '-' || (c >= '0' && c <= '9')) {
            std::size_t end = i + 1;
            bool exponent = false;
            while (end < text.size() &&
                   (std::strchr("0123456789+-.eE", text[end]) != nullptr && text[end] != '\0')) {
                exponent = exponent || text[end] == 'e' || text[end] == 'E';
                ++end;
            }
            if (exponent || end - i > 300) {
                const std::string token = text.substr(i, end - i);
                const double value = std::strtod(token.c_str(), nullptr);
                if (std::isinf(value))
                    throw InputError(printable(display) + ": line " + std::to_string(line) +
                                     ", column " + std::to_string(column) + ": number '" +
                                     printable(token, kMaxQuotedChars) +
                                     "' is out of the range of a double");
            }
            column += end - i - 1;
            i = end - 1;
        }
    }
}

} // namespace

std::string printable(std::string_view text, std::size_t maxChars) {
    std::string out;
    out.reserve(text.size());
    std::size_t shown = 0;
    for (std::size_t i = 0; i < text.size();) {
        if (shown >= maxChars) {
            out += "\xE2\x80\xA6"; // …
            break;
        }
        const unsigned char c = static_cast<unsigned char>(text[i]);
        ++shown;
        if (c >= 0x20 && c < 0x7F) {
            out += static_cast<char>(c);
            ++i;
        } else if (c == '\n') {
            out += "\\n";
            ++i;
        } else if (c == '\r') {
            out += "\\r";
            ++i;
        } else if (c == '\t') {
            out += "\\t";
            ++i;
        } else if (c < 0x80) {
            appendHex(out, c);
            ++i;
        } else if (const std::size_t n = utf8Length(text, i); n > 0) {
            out.append(text.substr(i, n));
            i += n;
        } else {
            appendHex(out, c);
            ++i;
        }
    }
    return out;
}

void requireRegularFile(const fs::path& file, std::uintmax_t maxBytes, const std::string& display) {
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0)
        throw InputError(printable(display) + ": can not be opened for reading (" +
                         std::strerror(errno) + ")");
    if (!S_ISREG(st.st_mode))
        refuseType(display, st);
    if (static_cast<std::uintmax_t>(st.st_size) > maxBytes)
        refuseSize(display, static_cast<std::uintmax_t>(st.st_size), maxBytes);
}

std::string readRegularFile(const fs::path& file, std::uintmax_t maxBytes,
                            const std::string& display) {
    // stat first, so that a device is never even opened; then the opened descriptor is
    // checked again (the path may have been swapped in between). O_NONBLOCK: opening a FIFO
    // never waits for a writer.
    requireRegularFile(file, maxBytes, display);
    const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        throw InputError(printable(display) + ": can not be opened for reading (" +
                         std::strerror(errno) + ")");
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0)
        throw InputError(printable(display) + ": can not be read (" + std::strerror(errno) + ")");
    if (!S_ISREG(st.st_mode))
        refuseType(display, st);
    if (static_cast<std::uintmax_t>(st.st_size) > maxBytes)
        refuseSize(display, static_cast<std::uintmax_t>(st.st_size), maxBytes);
    std::string text;
    // One byte more than fstat says, so that the end of the file is seen in one pass.
    text.resize(static_cast<std::size_t>(st.st_size) + 1);
    std::size_t have = 0;
    while (true) {
        if (have == text.size()) {
            // The file grew since fstat (a recording): read on, up to the cap.
            if (have > maxBytes)
                refuseSize(display, have, maxBytes);
            text.resize(have + std::max<std::size_t>(std::size_t(1) << 16, have / 8));
        }
        const ssize_t got = ::read(fd, text.data() + have, text.size() - have);
        if (got < 0) {
            if (errno == EINTR)
                continue;
            throw InputError(printable(display) + ": can not be read (" + std::strerror(errno) +
                             ")");
        }
        if (got == 0)
            break;
        have += static_cast<std::size_t>(got);
    }
    text.resize(have);
    if (have > maxBytes)
        refuseSize(display, have, maxBytes);
    return text;
}

nlohmann::json parseJsonDocument(const std::string& text, const std::string& display) {
    prescanJson(text, display);
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        std::string why = e.what();
        // "[json.exception.parse_error.101] parse error at line 1, …": the bracket tag
        // tells a user nothing.
        if (!why.empty() && why.front() == '[') {
            const std::size_t close = why.find("] ");
            if (close != std::string::npos)
                why.erase(0, close + 2);
        }
        throw InputError(printable(display) + ": not valid JSON (" + printable(why) + ")");
    }
}

nlohmann::json readJsonFile(const fs::path& file, std::uintmax_t maxBytes,
                            const std::string& display) {
    return parseJsonDocument(readRegularFile(file, maxBytes, display), display);
}

fs::path resolveInside(const fs::path& folder, const fs::path& relative, const std::string& place) {
    std::error_code ec;
    const fs::path base = fs::weakly_canonical(folder.empty() ? fs::path(".") : folder, ec);
    if (ec)
        throw InputError(place + "its folder can not be resolved (" + ec.message() + ")");
    const fs::path target = fs::weakly_canonical(base / relative, ec);
    if (ec)
        throw InputError(place + "can not be resolved (" + ec.message() + ")");
    const fs::path inside = target.lexically_relative(base);
    if (inside.empty() || inside == "." || *inside.begin() == "..")
        throw InputError(place + "leads outside the session folder (through a symbolic link); "
                                 "run files must stay inside it");
    return folder / relative;
}

} // namespace koopman
