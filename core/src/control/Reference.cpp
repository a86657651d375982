#include "koopman/control/Reference.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"

// The session's own CSV reader (private to koopman_data, exported from it): REF.csv is
// refused for exactly what a run file is, with the same file/row/column messages.
#include "../data/CsvTable.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace koopman {

RowVector Reference::at(Index k) const {
    return values.row(std::clamp<Index>(k, 0, values.rows() - 1));
}

Matrix Reference::preview(Index k, int horizon) const {
    Matrix rows(horizon, values.cols());
    for (int i = 0; i < horizon; ++i)
        rows.row(i) = at(k + 1 + i);
    return rows;
}

Reference readReferenceCsv(const std::filesystem::path& file, const ChannelList& outputs,
                           double ts) {
    const std::string display = printable(file.generic_string());
    detail::CsvReadOptions options;
    options.displayName = display;
    const detail::CsvTable table = detail::readCsvTable(file, options);
    std::string expected = "t";
    for (const Channel& c : outputs)
        expected += "," + c.name;
    bool headerOk = table.header.size() == outputs.size() + 1 && table.header[0] == "t";
    for (std::size_t j = 0; headerOk && j < outputs.size(); ++j)
        headerOk = table.header[j + 1] == outputs[j].name;
    if (!headerOk) {
        std::string got;
        for (const std::string& h : table.header)
            got += (got.empty() ? "" : ",") + h;
        throw InputError(display + ": row 1: the header must be '" + expected +
                         "' (the model's "
                         "outputs in order), not '" +
                         printable(got) + "'");
    }
    const Matrix& v = table.values;
    for (Index k = 0; k < v.rows(); ++k) {
        const double want = static_cast<double>(k) * ts;
        if (std::abs(v(k, 0) - want) > 1e-3 * ts) {
            char text[200];
            std::snprintf(text, sizeof text,
                          ": row %lld (sample %lld), column 't': %.9g s, but the reference must "
                          "have one row per sample at Ts = %g s (%.9g s here)",
                          static_cast<long long>(k + 2), static_cast<long long>(k), v(k, 0), ts,
                          want);
            throw InputError(display + text);
        }
    }
    Reference ref;
    ref.values = v.rightCols(v.cols() - 1);
    return ref;
}

} // namespace koopman
