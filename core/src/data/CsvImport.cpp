/// Plain CSV import: first column time, the user picks the input and output columns.
#include "CsvTable.h"
#include "NumberText.h"
#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/data/SessionIo.h"

#include <algorithm>

namespace fs = std::filesystem;

namespace koopman {

namespace {

std::string columnList(const std::vector<std::string>& header) {
    std::string s;
    for (std::size_t c = 1; c < header.size(); ++c)
        s += (s.empty() ? "" : ", ") + header[c];
    return printable(s, 4 * kMaxQuotedChars);
}

/// Indices (into the header) of the named columns; throws naming the file and the column.
std::vector<Index> resolve(const std::vector<std::string>& names,
                           const std::vector<std::string>& header, const std::string& place,
                           const char* role) {
    std::vector<Index> indices;
    for (const std::string& name : names) {
        const auto it = std::find(header.begin(), header.end(), name);
        if (it == header.end())
            throw InputError(place + "no column '" + printable(name) + "' for the " + role +
                             "s (the columns are: " + columnList(header) + ")");
        if (it == header.begin())
            throw InputError(place + "column '" + printable(name) +
                             "' is the time column (the first); it "
                             "can not be an " +
                             role);
        indices.push_back(static_cast<Index>(it - header.begin()));
    }
    return indices;
}

Matrix gather(const Matrix& values, const std::vector<Index>& columns) {
    Matrix out(values.rows(), static_cast<Index>(columns.size()));
    for (std::size_t i = 0; i < columns.size(); ++i)
        out.col(static_cast<Index>(i)) = values.col(columns[i]);
    return out;
}

ChannelList channelsOf(const std::vector<Index>& columns, const std::vector<std::string>& header) {
    ChannelList list;
    for (Index c : columns)
        list.push_back({header[static_cast<std::size_t>(c)], ""});
    return list;
}

} // namespace

Session loadCsvSession(const fs::path& csv, const CsvColumns& columns) {
    detail::CsvReadOptions options;
    options.displayName = csv.generic_string();
    const std::string place = detail::placeOf(options);
    detail::CsvTable table = detail::readCsvTable(csv, options);
    const std::vector<std::string>& header = table.header;
    if (header.size() < 3)
        throw InputError(place +
                         "needs a time column and at least one input and one output "
                         "column; the header has " +
                         std::to_string(header.size()));
    if (columns.inputs.empty() && columns.outputs.empty())
        throw InputError(place +
                         "choose which columns are inputs and which are outputs (the "
                         "columns are: " +
                         columnList(header) + ")");

    std::vector<Index> in = resolve(columns.inputs, header, place, "input");
    std::vector<Index> out = resolve(columns.outputs, header, place, "output");
    for (Index c : in)
        if (std::count(in.begin(), in.end(), c) > 1 || std::count(out.begin(), out.end(), c) > 0)
            throw InputError(place + "column '" + printable(header[static_cast<std::size_t>(c)]) +
                             "' is chosen twice (a column is one input or one output)");
    for (Index c : out)
        if (std::count(out.begin(), out.end(), c) > 1)
            throw InputError(place + "column '" + printable(header[static_cast<std::size_t>(c)]) +
                             "' is chosen twice as an output");
    // One list given: every other column is the other role. Both given: the columns left
    // over are kept as aux channels (plotted, saved, used by no model).
    std::vector<Index> rest;
    for (Index c = 1; c < static_cast<Index>(header.size()); ++c)
        if (std::find(in.begin(), in.end(), c) == in.end() &&
            std::find(out.begin(), out.end(), c) == out.end())
            rest.push_back(c);
    if (in.empty())
        in.swap(rest);
    else if (out.empty())
        out.swap(rest);
    if (in.empty() || out.empty())
        throw InputError(place + "no column is left for the " +
                         (in.empty() ? "inputs" : "outputs") +
                         " (the columns are: " + columnList(header) + ")");

    // Time must increase; checked here so the message can name the CSV row.
    for (Index k = 1; k < table.values.rows(); ++k)
        if (!(table.values(k, 0) > table.values(k - 1, 0)))
            throw InputError(place + "row " + std::to_string(k + 2) + " (sample " +
                             std::to_string(k) + "), column '" + printable(header[0]) + "': time " +
                             detail::formatNumber(table.values(k, 0)) +
                             " does not increase (previous sample at " +
                             detail::formatNumber(table.values(k - 1, 0)) + ")");

    Session s;
    s.name = csv.stem().string();
    s.rig = {{"kind", "csv-import"}, {"description", "imported from " + csv.filename().string()}};
    s.inputs = channelsOf(in, header);
    s.outputs = channelsOf(out, header);
    s.aux = channelsOf(rest, header);
    Run run;
    run.name = s.name.empty() ? "run" : s.name;
    run.role = RunRole::Train;
    run.t = table.values.col(0);
    run.u = gather(table.values, in);
    run.y = gather(table.values, out);
    run.aux = gather(table.values, rest);
    s.runs.push_back(std::move(run));
    s.source = csv;
    s.warnings = std::move(table.warnings);
    s.samplePeriod = medianSamplePeriod(s);
    validateSession(s);
    return s;
}

} // namespace koopman
