#pragma once
/// @file Utf.h
/// @brief UTF-8 text as the code points MATLAB (UTF-16 char) and NumPy ('<U', UTF-32) store.
#include <cstdint>
#include <string>
#include <vector>

namespace koopman::detail {

/// The code points of UTF-8 `text`; a byte that does not start a well-formed sequence
/// becomes U+FFFD (channel names are checked on import, so this only guards the export).
[[nodiscard]] inline std::vector<char32_t> codePoints(const std::string& text) {
    std::vector<char32_t> out;
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
    for (std::size_t i = 0; i < text.size();) {
        const unsigned char b = byte(i);
        const int length = b < 0x80           ? 1
                           : (b >> 5) == 0x6  ? 2
                           : (b >> 4) == 0xE  ? 3
                           : (b >> 3) == 0x1E ? 4
                                              : 0;
        bool ok = length > 0 && i + std::size_t(length) <= text.size();
        char32_t c = length == 1 ? b : length == 2 ? b & 0x1F : length == 3 ? b & 0x0F : b & 0x07;
        for (int k = 1; ok && k < length; ++k) {
            ok = (byte(i + std::size_t(k)) & 0xC0) == 0x80;
            c = (c << 6) | (byte(i + std::size_t(k)) & 0x3F);
        }
        ok = ok && c <= 0x10FFFF && !(c >= 0xD800 && c <= 0xDFFF);
        out.push_back(ok ? c : char32_t(0xFFFD));
        i += ok ? std::size_t(length) : 1;
    }
    return out;
}

/// UTF-16 code units (surrogate pairs above U+FFFF), as a MATLAB char array holds them.
[[nodiscard]] inline std::vector<std::uint16_t> utf16(const std::string& text) {
    std::vector<std::uint16_t> out;
    for (char32_t c : codePoints(text)) {
        if (c < 0x10000) {
            out.push_back(std::uint16_t(c));
        } else {
            c -= 0x10000;
            out.push_back(std::uint16_t(0xD800 + (c >> 10)));
            out.push_back(std::uint16_t(0xDC00 + (c & 0x3FF)));
        }
    }
    return out;
}

} // namespace koopman::detail
