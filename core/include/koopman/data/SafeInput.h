#pragma once
/// @file SafeInput.h
/// @brief Reading what a user or a rig hands the workbench without letting it crash, hang or
/// mislead: size and nesting caps, regular files only, names made printable in messages
/// (docs/hardening.md lists the caps and the rules).
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace koopman {

/// Deepest nesting of arrays and objects any JSON reader accepts. The documents the
/// workbench writes nest fewer than 10 levels; a deeper one is refused before it is parsed
/// (a copy of a 200,000-level document overflowed the stack).
inline constexpr int kMaxJsonDepth = 64;
/// Largest session.json read (a session lists runs, not samples).
inline constexpr std::uintmax_t kMaxSessionJsonBytes = std::uintmax_t(64) << 20;
/// Largest saved model, workspace or results JSON read.
inline constexpr std::uintmax_t kMaxDocumentBytes = std::uintmax_t(1) << 30;
/// Largest run CSV or plain CSV session read (about 10^7 rows of a few channels).
inline constexpr std::uintmax_t kMaxRunFileBytes = std::uintmax_t(1) << 30;
/// Longest cell or header text a message quotes; longer text is cut with "…".
inline constexpr std::size_t kMaxQuotedChars = 120;

/// `text` as a message may quote it on one line: control characters become escapes
/// (\n, \r, \t, other bytes < 0x20, 0x7f and C1 controls as \xNN), bytes that are not UTF-8
/// become \xNN, so do the Unicode line/paragraph separators and bidi controls (each byte), and text
/// longer than `maxChars` characters is cut with "…". Printable text (any language) passes
/// unchanged; a backslash is kept as it is, so applying it to a whole message that already holds
/// escaped names changes nothing. Every message that embeds a user's name (file, run, channel,
/// field) or cell goes through this.
[[nodiscard]] std::string printable(std::string_view text,
                                    std::size_t maxChars = std::string_view::npos);

/// The contents of `file`, refused with an InputError naming `display` (the file as messages
/// name it) when it is not a regular file (a FIFO, a device such as /dev/zero, a folder:
/// checked on the opened descriptor, opened without blocking), when it is larger than
/// `maxBytes`, or when it can not be read.
[[nodiscard]] std::string readRegularFile(const std::filesystem::path& file,
                                          std::uintmax_t maxBytes, const std::string& display);

/// Throws an InputError naming `display` unless `file` is a regular file (after symlinks)
/// of at most `maxBytes`: the check readRegularFile makes, for readers that open the file
/// themselves (libmatio).
void requireRegularFile(const std::filesystem::path& file, std::uintmax_t maxBytes,
                        const std::string& display);

/// Parses JSON text. Refuses, with one InputError line naming `display` and the line and
/// column: nesting deeper than kMaxJsonDepth, a number out of the range of a double (1e999),
/// and any syntax error. Never lets a nlohmann exception out.
[[nodiscard]] nlohmann::json parseJsonDocument(const std::string& text, const std::string& display);

/// readRegularFile + parseJsonDocument.
[[nodiscard]] nlohmann::json readJsonFile(const std::filesystem::path& file,
                                          std::uintmax_t maxBytes, const std::string& display);

/// `folder / relative` resolved (std::filesystem::weakly_canonical, so symlinks are
/// followed) and checked to lie inside the resolved folder: a symlink anywhere on the way
/// that leads out of it is refused with an InputError starting with `place`. The message
/// names the path only, never what the file holds.
[[nodiscard]] std::filesystem::path resolveInside(const std::filesystem::path& folder,
                                                  const std::filesystem::path& relative,
                                                  const std::string& place);

} // namespace koopman
