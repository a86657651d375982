#pragma once
/// @file CsvTable.h
/// @brief Reads a numeric CSV file with a header row (private to koopman_data).
#include "koopman/Types.h"

#include <filesystem>
#include <string>
#include <vector>

namespace koopman::detail {

/// @brief A parsed CSV file: the header's column names and every data row, all finite.
struct CsvTable {
    std::vector<std::string> header;
    Matrix values; ///< rows x header.size()
    std::vector<std::string> warnings;
};

struct CsvReadOptions {
    std::string displayName; ///< the file as messages name it
    std::string run;         ///< run name for messages; empty for a plain CSV import
    /// A run being recorded may end in a line torn by the interruption (CONTRACT.md): when
    /// set, a last line that fails to parse is dropped with a warning instead of an error.
    bool tolerateTornLastLine = false;
    /// Accept a header-only file (an incomplete recording that has not got a sample yet).
    bool allowNoRows = false;
    /// A session's run file: the workbench writes whole lines only, so a last data line
    /// without its newline was cut by an interruption (it may end inside a number and still
    /// parse). When set it is never a sample: dropped with a warning naming the row.
    bool unterminatedLastLineIsTorn = false;
};

/// Throws InputError naming file, run, row (the file's line number, the header being row 1)
/// with the 0-based sample index, and column for: a missing or empty file, a header-only
/// file, a row with the wrong number of fields, an empty / non-numeric / NaN / infinite /
/// out-of-range cell, and a column name repeated in the header; also a file that is not a
/// regular file or is larger than kMaxRunFileBytes (koopman/data/SafeInput.h).
[[nodiscard]] CsvTable readCsvTable(const std::filesystem::path& file,
                                    const CsvReadOptions& options);

/// "<file>: run 'r', " or "<file>: " — the start of every message about the file.
[[nodiscard]] std::string placeOf(const CsvReadOptions& options);

} // namespace koopman::detail
