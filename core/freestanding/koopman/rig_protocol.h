#pragma once
/// @file rig_protocol.h
/// @brief The line format of the rig protocol (shared/PROTOCOL.md, version 1), freestanding.
///
/// Included by the firmware (gcc-avr 5.4: C++11 at most, no STL, no exceptions, no heap) and
/// by the host's frame parser, so that both sides frame and check lines with the same code.
/// Plain functions on char buffers only: CRC-8, framing a payload as `PAYLOAD*HH\n`, checking a
/// received line, splitting a payload into space-separated fields, assembling lines from bytes.
#include <stddef.h>
#include <stdint.h>

namespace koopman {
namespace rigproto {

/// Protocol version this header implements.
static const int kProtocolVersion = 1;
/// Longest line, in bytes, not counting its terminating "\n" (nor a "\r" before it).
/// Senders stay within it including the "\n"; receivers accept it without.
static const size_t kMaxLine = 255;
/// Bytes a payload may take so that `PAYLOAD*HH\n` stays within kMaxLine.
static const size_t kMaxPayload = kMaxLine - 4;

/// CRC-8: polynomial 0x07, initial value 0x00, no reflection, no final XOR.
/// Check value: crc8("123456789", 9) == 0xF4.
inline uint8_t crc8(const char* data, size_t length) {
    uint8_t crc = 0;
    for (size_t i = 0; i < length; ++i) {
        crc = static_cast<uint8_t>(crc ^ static_cast<uint8_t>(data[i]));
        for (int bit = 0; bit < 8; ++bit)
            crc = (crc & 0x80) ? static_cast<uint8_t>((crc << 1) ^ 0x07)
                               : static_cast<uint8_t>(crc << 1);
    }
    return crc;
}

/// Upper-case hex digit of the low four bits of `value`.
inline char hexDigit(unsigned value) { return "0123456789ABCDEF"[value & 0x0F]; }

/// Value of an upper-case hex digit, or -1 (the protocol sends upper case only).
inline int hexValue(char c) {
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

/// Writes `PAYLOAD*HH\n` and a terminating NUL into `out`. Returns the bytes written (without
/// the NUL), or 0 when the frame would exceed kMaxLine or `outSize`, or when the payload holds a
/// byte that would break the framing ('*', '\r', '\n', NUL).
inline size_t formatFrame(const char* payload, size_t payloadLength, char* out, size_t outSize) {
    if (payloadLength > kMaxPayload || outSize < payloadLength + 5)
        return 0;
    for (size_t i = 0; i < payloadLength; ++i) {
        const char c = payload[i];
        if (c == '*' || c == '\r' || c == '\n' || c == '\0')
            return 0;
        out[i] = c;
    }
    const uint8_t crc = crc8(payload, payloadLength);
    out[payloadLength] = '*';
    out[payloadLength + 1] = hexDigit(crc >> 4);
    out[payloadLength + 2] = hexDigit(crc);
    out[payloadLength + 3] = '\n';
    out[payloadLength + 4] = '\0';
    return payloadLength + 4;
}

/// Why a received line was rejected (negative results of checkFrame).
enum FrameStatus {
    kFrameEmpty = -1,   ///< nothing but the terminator
    kFrameTooLong = -2, ///< more than kMaxLine bytes
    kFrameNoCrc = -3,   ///< no '*' followed by exactly two characters
    kFrameBadHex = -4,  ///< the two characters are not upper-case hex digits
    kFrameBadCrc = -5   ///< the CRC does not match the payload
};

/// Checks one received line given without its "\n"; one trailing "\r" is ignored. Returns the
/// payload's length (the payload is line[0, result)) when the CRC matches, else a FrameStatus.
inline int checkFrame(const char* line, size_t length) {
    if (length > 0 && line[length - 1] == '\r')
        length--;
    if (length == 0)
        return kFrameEmpty;
    if (length > kMaxLine)
        return kFrameTooLong;
    if (length < 3 || line[length - 3] != '*')
        return kFrameNoCrc;
    const int high = hexValue(line[length - 2]);
    const int low = hexValue(line[length - 1]);
    if (high < 0 || low < 0)
        return kFrameBadHex;
    const size_t payloadLength = length - 3;
    if (crc8(line, payloadLength) != static_cast<uint8_t>(high * 16 + low))
        return kFrameBadCrc;
    return static_cast<int>(payloadLength);
}

/// Splits `payload` (NUL-terminated, modified in place) at single spaces: each ' ' becomes a NUL
/// and `fields` receives the start of every field. Returns the number of fields, or -1 when
/// there are more than `maxFields` or a field is empty (leading, trailing or double space).
inline int splitFields(char* payload, char** fields, int maxFields) {
    int count = 0;
    char* start = payload;
    for (char* p = payload;; ++p) {
        if (*p == ' ' || *p == '\0') {
            const bool end = (*p == '\0');
            if (p == start || count >= maxFields)
                return (p == start && end && count == 0) ? 0 : -1;
            fields[count++] = start;
            if (end)
                return count;
            *p = '\0';
            start = p + 1;
        }
    }
}

/// Parses a decimal integer without sign that fits in 32 bits (the `k` of `U` and `S`).
/// Returns false on an empty string, any other character, or overflow.
inline bool parseUnsigned(const char* text, uint32_t* value) {
    if (*text == '\0')
        return false;
    uint32_t v = 0;
    for (const char* p = text; *p; ++p) {
        if (*p < '0' || *p > '9')
            return false;
        const uint32_t digit = static_cast<uint32_t>(*p - '0');
        if (v > (0xFFFFFFFFu - digit) / 10u)
            return false;
        v = v * 10u + digit;
    }
    *value = v;
    return true;
}

/// Writes `value` in decimal into `out` (at least 11 bytes) with a NUL; returns its length.
inline size_t formatUnsigned(uint32_t value, char* out) {
    char reversed[10];
    size_t n = 0;
    do {
        reversed[n++] = static_cast<char>('0' + value % 10u);
        value /= 10u;
    } while (value != 0);
    for (size_t i = 0; i < n; ++i)
        out[i] = reversed[n - 1 - i];
    out[n] = '\0';
    return n;
}

/// Assembles lines from received bytes: feed it one byte at a time with lineBufferPush.
struct LineBuffer {
    char data[kMaxLine + 2]; ///< the line so far; NUL-terminated once complete
    size_t length;           ///< bytes in data
    bool overflow;           ///< the current line has grown past kMaxLine (+ one "\r")
    bool complete;           ///< data holds a complete line; the next byte starts a new one
};

/// Empties a line buffer (also its initial state).
inline void lineBufferReset(LineBuffer& buffer) {
    buffer.length = 0;
    buffer.overflow = false;
    buffer.complete = false;
    buffer.data[0] = '\0';
}

/// Result of lineBufferPush.
enum LineEvent {
    kLinePending = 0,  ///< the byte was stored (or dropped, in an overlong line); the line goes on
    kLineComplete = 1, ///< a "\n" ended a line: data[0, length) holds it, NUL-terminated
    kLineOverflow = 2  ///< a "\n" ended a line that was too long; it was discarded
};

/// Feeds one byte. After kLineComplete the line stays readable until the next push.
inline LineEvent lineBufferPush(LineBuffer& buffer, char c) {
    if (buffer.complete)
        lineBufferReset(buffer);
    if (c == '\n') {
        if (buffer.overflow) {
            lineBufferReset(buffer);
            return kLineOverflow;
        }
        buffer.data[buffer.length] = '\0';
        buffer.complete = true;
        return kLineComplete;
    }
    if (buffer.overflow)
        return kLinePending;
    if (buffer.length >= kMaxLine + 1) { // room for kMaxLine bytes and one "\r"
        buffer.overflow = true;
        return kLinePending;
    }
    buffer.data[buffer.length++] = c;
    return kLinePending;
}

} // namespace rigproto
} // namespace koopman
