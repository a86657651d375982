#include "report/HealthTable.h"

#include <cstdio>
#include <string>

namespace kw {

namespace {

std::string shortNumber(const std::optional<double>& v) {
    if (!v)
        return "—";
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", *v);
    return text;
}

} // namespace

std::optional<Table> healthTable(const koopman::SweepResult& result) {
    Table t;
    t.id = "Health";
    t.caption = "Numerical health of the cells whose fit has a warning (docs/health.md): the "
                "rank the solver kept of the regressor columns, the Gram's condition number, "
                "the state matrix's spectral radius and the warnings in words.";
    t.header = {"cell", "rank / columns", "condition", "spectral radius", "warnings"};
    for (const auto& cell : result.cells) {
        const auto& h = cell.outcome.health;
        if (!h || h->warnings.empty())
            continue;
        std::string words;
        for (const std::string& w : h->warnings)
            words += (words.empty() ? "" : "; ") + w;
        const auto* reg = h->regression ? &*h->regression : nullptr;
        t.rows.push_back(
            {cell.label(),
             reg ? std::to_string(reg->rank) + " / " + std::to_string(reg->columns) : "—",
             reg ? shortNumber(reg->conditionNumber) : "—",
             h->stability ? shortNumber(h->stability->spectralRadius) : "—", words});
    }
    if (t.rows.empty())
        return std::nullopt;
    return t;
}

} // namespace kw
