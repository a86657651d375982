#include "report/ResultsCsv.h"

#include <nlohmann/json.hpp>

#include <sstream>

namespace kw {

using koopman::FitStatus;
using koopman::PartSetScore;

namespace {

std::string quoted(const std::string& field) {
    if (field.find_first_of(",\"\n\r") == std::string::npos)
        return field;
    std::string out = "\"";
    for (char c : field)
        out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + '"';
}

std::string num(const std::optional<double>& v) {
    if (!v)
        return {};
    // The shortest text that reads back to the same double (nlohmann's dtoa): 0.1, not
    // 0.10000000000000001.
    return nlohmann::json(*v).dump();
}

template <typename T>
std::string opt(const std::optional<T>& v) {
    return v ? std::to_string(*v) : std::string();
}

/// status, nrmse, per output, samples of one set; empty fields for a set that was not scored.
void scoreFields(std::vector<std::string>& row, const PartSetScore* score, std::size_t outputs,
                 FitStatus outcome) {
    const bool none = !score || outcome == FitStatus::Refused || outcome == FitStatus::Failed;
    row.push_back(none ? koopman::toString(outcome) : koopman::toString(score->status));
    row.push_back(none ? std::string() : num(score->nrmse));
    for (std::size_t j = 0; j < outputs; ++j)
        row.push_back(none || j >= score->perOutput.size() ? std::string()
                                                           : num(score->perOutput[j]));
    row.push_back(none ? std::string() : std::to_string(score->samples));
}

/// rank, columns, condition number, spectral radius, modes outside, warnings ("; "-joined);
/// empty fields where the fit has no such number (SSM regression, refused and failed cells).
void healthFields(std::vector<std::string>& row, const std::optional<koopman::FitHealth>& h) {
    const auto* reg = h && h->regression ? &*h->regression : nullptr;
    const auto* stab = h && h->stability ? &*h->stability : nullptr;
    row.push_back(reg ? std::to_string(reg->rank) : std::string());
    row.push_back(reg ? std::to_string(reg->columns) : std::string());
    row.push_back(reg ? num(reg->conditionNumber) : std::string());
    row.push_back(stab ? num(stab->spectralRadius) : std::string());
    row.push_back(stab && stab->spectralRadius ? std::to_string(stab->modesOutside)
                                               : std::string());
    std::string words;
    if (h)
        for (const std::string& w : h->warnings)
            words += (words.empty() ? "" : "; ") + w;
    row.push_back(words);
}

} // namespace

std::vector<std::string> resultsCsvColumns(const koopman::SweepResult& result,
                                           const koopman::Session& session) {
    std::vector<std::string> c{"basis", "model", "degree", "delays", "best", "status", "reason",
                               "basis_dim", "lifted_dim", "regressor_dim", "order"};
    for (const char* set : {"validation", "train", "test"}) {
        const std::string s = set;
        c.push_back(s + "_status");
        c.push_back(s + "_nrmse");
        for (const auto& out : session.outputs)
            c.push_back(s + "_nrmse_" + out.name);
        c.push_back(s + "_samples");
    }
    c.push_back("improvement_train");
    c.push_back("improvement_test");
    if (result.request.horizon > 0) {
        const std::string h = std::to_string(result.request.horizon);
        c.push_back("train_h" + h + "_nrmse");
        c.push_back("test_h" + h + "_nrmse");
    }
    c.push_back("fit_seconds");
    // The fit's numerical health (docs/health.md), last so that earlier columns keep their place.
    for (const char* h : {"health_rank", "health_columns", "health_condition_number",
                          "health_spectral_radius", "health_modes_outside", "health_warnings"})
        c.push_back(h);
    return c;
}

std::string resultsCsv(const koopman::SweepResult& result, const koopman::Session& session) {
    std::ostringstream s;
    const auto header = resultsCsvColumns(result, session);
    for (std::size_t i = 0; i < header.size(); ++i)
        s << (i ? "," : "") << quoted(header[i]);
    s << '\n';
    const std::size_t n = session.outputs.size();
    for (const auto& cell : result.cells) {
        const auto& o = cell.outcome;
        std::vector<std::string> row{cell.basis, cell.model,
                                     cell.baseline ? std::string() : std::to_string(cell.degree),
                                     std::to_string(cell.delays), cell.best ? "true" : "false",
                                     koopman::toString(o.status), o.reason,
                                     opt(o.dims.basisDim), opt(o.dims.liftedDim),
                                     std::to_string(o.dims.regressorDim), opt(o.dims.order)};
        scoreFields(row, o.validation ? &*o.validation : nullptr, n, o.status);
        scoreFields(row, &o.train, n, o.status);
        scoreFields(row, &o.test, n, o.status);
        const auto imp = result.improvementOf(cell);
        row.push_back(num(imp.train));
        row.push_back(num(imp.test));
        if (result.request.horizon > 0) {
            row.push_back(o.trainAhead ? num(o.trainAhead->nrmse) : std::string());
            row.push_back(o.testAhead ? num(o.testAhead->nrmse) : std::string());
        }
        row.push_back(num(o.fitSeconds));
        healthFields(row, o.health);
        for (std::size_t i = 0; i < row.size(); ++i)
            s << (i ? "," : "") << quoted(row[i]);
        s << '\n';
    }
    return s.str();
}

} // namespace kw
