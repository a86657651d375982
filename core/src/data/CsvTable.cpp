#include "CsvTable.h"

#include "NumberText.h"
#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"

#include <string_view>

namespace koopman::detail {

namespace {

std::string readWholeFile(const std::filesystem::path& file, const CsvReadOptions& options) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec))
        throw InputError(placeOf(options) + "file not found");
    if (std::filesystem::is_directory(file, ec))
        throw InputError(placeOf(options) + "is a folder, not a CSV file");
    // The place without its ": " (readRegularFile adds it).
    std::string place = placeOf(options);
    place.erase(place.find_last_not_of(", :") + 1);
    return readRegularFile(file, kMaxRunFileBytes, place);
}

std::vector<std::string_view> splitLines(std::string_view text) {
    std::vector<std::string_view> lines;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = text.find('\n', start);
        if (end == std::string_view::npos) {
            lines.push_back(text.substr(start));
            break;
        }
        lines.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    // Blank lines at the end (the final newline, an editor's extra ones) are not rows.
    while (!lines.empty() && trimBlanks(lines.back()).empty())
        lines.pop_back();
    return lines;
}

void splitFields(std::string_view line, std::vector<std::string_view>& fields) {
    fields.clear();
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        if (comma == std::string_view::npos) {
            fields.push_back(line.substr(start));
            return;
        }
        fields.push_back(line.substr(start, comma - start));
        start = comma + 1;
    }
}

std::string headerName(std::string_view field) {
    field = trimBlanks(field);
    if (field.size() >= 2 && field.front() == '"' && field.back() == '"')
        field = field.substr(1, field.size() - 2);
    return std::string(field);
}

std::string rowPlace(const CsvReadOptions& options, std::size_t line) {
    return placeOf(options) + "row " + std::to_string(line + 1) + " (sample " +
           std::to_string(line - 1) + ")";
}

/// Parses one data line into `row`; returns an empty string or what is wrong with it.
std::string parseRow(std::string_view line, const std::vector<std::string>& header,
                     std::vector<std::string_view>& fields, double* row) {
    splitFields(line, fields);
    if (fields.size() != header.size()) {
        std::string why = std::to_string(fields.size()) + " field" +
                          (fields.size() == 1 ? "" : "s") + ", the header has " +
                          std::to_string(header.size());
        if (fields.size() == 1 && line.find(';') != std::string_view::npos)
            why += " (the separator must be ',' and the decimal mark '.')";
        return why;
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
        const NumberStatus status = parseNumber(fields[c], row[c]);
        if (status != NumberStatus::Ok)
            return "column '" + printable(header[c], kMaxQuotedChars) +
                   "': " + describeBadNumber(status, fields[c]);
    }
    return {};
}

} // namespace

std::string placeOf(const CsvReadOptions& options) {
    return printable(options.displayName) + ": " +
           (options.run.empty() ? "" : "run '" + printable(options.run) + "', ");
}

CsvTable readCsvTable(const std::filesystem::path& file, const CsvReadOptions& options) {
    std::string text = readWholeFile(file, options);
    if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0)
        text.erase(0, 3); // a UTF-8 byte order mark, as spreadsheet programs write it
    std::vector<std::string_view> lines = splitLines(text);
    if (lines.empty())
        throw InputError(placeOf(options) + "empty file (no header, no data)");
    CsvTable table;
    // splitLines dropped only blank lines at the end: the last line kept ends the text when
    // the file has no final newline (trailing blanks aside).
    if (options.unterminatedLastLineIsTorn && lines.size() > 1) {
        const std::string_view last = lines.back();
        const std::size_t after = static_cast<std::size_t>(last.data() - text.data()) + last.size();
        if (text.find('\n', after) == std::string::npos) {
            table.warnings.push_back(rowPlace(options, lines.size() - 1) +
                                     ": ignored the last line, cut before its end (no newline "
                                     "after it): a torn line is never a sample");
            lines.pop_back();
        }
    }

    std::vector<std::string_view> fields;
    splitFields(lines[0], fields);
    for (std::size_t c = 0; c < fields.size(); ++c) {
        table.header.push_back(headerName(fields[c]));
        for (std::size_t before = 0; before < c; ++before)
            if (table.header[before] == table.header[c])
                throw InputError(placeOf(options) + "column '" +
                                 printable(table.header[c], kMaxQuotedChars) +
                                 "' appears twice in the header (columns " +
                                 std::to_string(before + 1) + " and " + std::to_string(c + 1) +
                                 ")");
    }

    std::size_t rows = lines.size() - 1;
    const std::size_t cols = table.header.size();
    // Parsed row-major (one line at a time), transposed into the column-major Matrix at the end.
    std::vector<double> values(rows * cols);
    for (std::size_t line = 1; line < lines.size(); ++line) {
        const std::string why =
            parseRow(lines[line], table.header, fields, values.data() + (line - 1) * cols);
        if (why.empty())
            continue;
        if (options.tolerateTornLastLine && line + 1 == lines.size()) {
            table.warnings.push_back(rowPlace(options, line) +
                                     ": ignored the torn last line of an incomplete recording (" +
                                     why + ")");
            rows--;
            break;
        }
        // "row 4 (sample 2), column 'u': …" for a bad cell, "row 4 (sample 2): 2 fields…".
        const bool aboutCell = why.rfind("column '", 0) == 0;
        throw InputError(rowPlace(options, line) + (aboutCell ? ", " : ": ") + why);
    }
    if (rows == 0 && !options.allowNoRows)
        throw InputError(placeOf(options) + "no data rows (only a header)");

    table.values =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            values.data(), static_cast<Index>(rows), static_cast<Index>(cols));
    return table;
}

} // namespace koopman::detail
