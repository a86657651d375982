#include "koopman/evaluation/FitHealth.h"

#include "koopman/Error.h"
#include "koopman/models/MinNormSolver.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace koopman {

namespace {

/// A number in words: "15.98", "3.2e+13".
std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", v);
    return text;
}

std::string percent(double fraction) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f%%", 100.0 * fraction);
    return text;
}

std::string listed(const std::vector<std::string>& names, Index count) {
    std::string s;
    for (const std::string& name : names)
        s += (s.empty() ? "" : ", ") + name;
    if (count > static_cast<Index>(names.size()))
        s += (s.empty() ? "" : ", ") + std::string("…");
    return s;
}

nlohmann::json optionalNumber(const std::optional<double>& v) {
    if (!v || !std::isfinite(*v))
        return nullptr;
    return *v;
}

std::optional<double> numberField(const nlohmann::json& j, const char* key) {
    if (!j.contains(key) || j[key].is_null())
        return std::nullopt;
    if (!j[key].is_number())
        throw InputError(std::string("health: field '") + key + "' must be a number or null");
    return j[key].get<double>();
}

nlohmann::json columnsJson(Index count, const std::vector<std::string>& first) {
    return {{"count", count}, {"first", first}};
}

void readColumns(const nlohmann::json& j, const char* key, Index& count,
                 std::vector<std::string>& first) {
    if (!j.contains(key) || !j[key].is_object())
        throw InputError(std::string("health: field '") + key + "' must be {count, first}");
    count = j[key].value("count", Index{0});
    first = j[key].value("first", std::vector<std::string>{});
}

RegressionHealth namedRegression(const RegressionDiagnostics& d, const Model& model,
                                 const Session& session) {
    RegressionHealth r;
    r.pairs = d.rows;
    r.columns = d.columns;
    r.rank = d.rank;
    if (d.rank > 0)
        r.conditionNumber = d.conditionNumber();
    if (d.ridge > 0.0)
        r.ridgeConditionNumber = d.regularizedConditionNumber();
    r.form = d.kernelForm ? "kernel" : "gram";
    r.collinearCount = d.collinearCount();
    const auto lifted = static_cast<Index>(model.dimensions().liftedDim.value_or(0));
    for (Index j : d.dependentColumns)
        r.collinearFirst.push_back(regressorColumnName(model.config(), lifted, j, session));
    r.constantCount = d.constantCount;
    for (Index j : d.constantColumns)
        r.constantFirst.push_back(regressorColumnName(model.config(), lifted, j, session));
    return r;
}

void regressionWarnings(const RegressionHealth& r, std::vector<std::string>& out) {
    if (r.rank < r.columns) {
        std::string w = "rank-deficient fit: the solver kept rank " + std::to_string(r.rank) +
                        " of " + std::to_string(r.columns) + " regressor columns (" +
                        std::to_string(r.collinearCount) + " collinear";
        if (!r.collinearFirst.empty())
            w += ": " + listed(r.collinearFirst, r.collinearCount);
        w += ")";
        if (r.constantCount > 0)
            w += "; " + std::to_string(r.constantCount) +
                 " constant: " + listed(r.constantFirst, r.constantCount);
        out.push_back(w);
    } else if (r.constantCount > 0) {
        out.push_back("constant regressor columns: " + std::to_string(r.constantCount) + " (" +
                      listed(r.constantFirst, r.constantCount) + ")");
    }
    const std::optional<double> faced =
        r.ridgeConditionNumber ? r.ridgeConditionNumber : r.conditionNumber;
    if (faced && *faced > kNearSingularCondition)
        out.push_back("near-singular fit: the condition number of the " +
                      std::string(r.ridgeConditionNumber ? "ridge-shifted " : "") + "Gram is " +
                      number(*faced) + " (above " + number(kNearSingularCondition) +
                      "): its coefficients are decided by rounding");
    if (r.pairs < r.columns)
        out.push_back("interpolating fit: " + std::to_string(r.pairs) + " snapshot pairs for " +
                      std::to_string(r.columns) +
                      " regressor columns (fewer pairs than regressors): it can reproduce the "
                      "training pairs exactly, so its training NRMSE says nothing");
}

void stabilityWarnings(const StabilityHealth& s, std::vector<std::string>& out) {
    if (s.modesOutside > 0 && s.spectralRadius)
        out.push_back("unstable model: spectral radius " + number(*s.spectralRadius) + " of " +
                      s.matrix + ", " + std::to_string(s.modesOutside) +
                      (s.modesOutside == 1 ? " mode" : " modes") + " outside the unit circle");
}

void rangeWarnings(const std::vector<ChannelRangeHealth>& channels, std::vector<std::string>& out) {
    std::string listedChannels;
    for (const ChannelRangeHealth& c : channels) {
        if (!(c.fractionOutside > kOutsideRangeFraction || c.maxAbsScaled > kFarOutsideRange))
            continue;
        listedChannels += (listedChannels.empty() ? "" : "; ") + c.role + " '" + c.channel + "' " +
                          percent(c.fractionOutside) + " of samples, up to " +
                          number(c.maxAbsScaled) + " in scaled units";
    }
    if (!listedChannels.empty())
        out.push_back("test data outside the training range [-1, 1]: " + listedChannels +
                      " (the model extrapolates there)");
}

void nrmseWarning(const char* set, const PartSetScore& score, std::vector<std::string>& out) {
    if (score.nrmse && *score.nrmse > 1.0)
        out.push_back(std::string(set) + " NRMSE " + number(*score.nrmse) +
                      " is above 1: worse than a constant at the mean");
}

} // namespace

std::vector<ChannelRangeHealth> testRangeHealth(const std::vector<Part>& scaledTest,
                                                const Session& session) {
    std::vector<ChannelRangeHealth> out;
    const auto channel = [&](const std::string& name, const char* role, bool output, Index col) {
        ChannelRangeHealth c;
        c.channel = name;
        c.role = role;
        Index outside = 0;
        for (const Part& p : scaledTest) {
            const auto values = output ? p.y.col(col) : p.u.col(col);
            for (Index k = 0; k < values.size(); ++k) {
                const double magnitude = std::abs(values(k));
                // Non-finite counts as outside and as far as it goes; 1 + 1e-12 forgives the
                // rounding of a training extreme that recurs in the test data.
                if (!(magnitude <= 1.0 + 1e-12)) {
                    ++outside;
                    c.maxAbsScaled =
                        std::isnan(magnitude) ? HUGE_VAL : std::max(c.maxAbsScaled, magnitude);
                } else {
                    c.maxAbsScaled = std::max(c.maxAbsScaled, magnitude);
                }
            }
            c.samples += values.size();
        }
        c.fractionOutside = c.samples > 0 ? static_cast<double>(outside) / c.samples : 0.0;
        out.push_back(c);
    };
    for (Index j = 0; j < session.outputCount(); ++j)
        channel(session.outputs[j].name, "output", true, j);
    for (Index j = 0; j < session.inputCount(); ++j)
        channel(session.inputs[j].name, "input", false, j);
    return out;
}

FitHealth assessFitHealth(const Model& model, const Session& session,
                          const std::vector<Part>& scaledTest, const PartSetScore& train,
                          const PartSetScore& test) {
    FitHealth h;
    if (const RegressionDiagnostics* d = model.regressionDiagnostics())
        h.regression = namedRegression(*d, model, session);
    h.stability = modelStability(model);
    h.testRange = testRangeHealth(scaledTest, session);
    if (h.regression)
        regressionWarnings(*h.regression, h.warnings);
    if (h.stability)
        stabilityWarnings(*h.stability, h.warnings);
    rangeWarnings(h.testRange, h.warnings);
    nrmseWarning("training", train, h.warnings);
    nrmseWarning("test", test, h.warnings);
    return h;
}

nlohmann::json FitHealth::toJson() const {
    // CONTRACT.md's flat layout (rank, columns, gram_condition, spectral_radius,
    // unstable_modes, test_outside_range, warnings), null where a figure does not apply, and
    // the detail beside it (docs/health.md).
    nlohmann::json j;
    const RegressionHealth* r = regression ? &*regression : nullptr;
    const auto count = [&](Index v) { return r ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["rank"] = count(r ? r->rank : 0);
    j["columns"] = count(r ? r->columns : 0);
    j["pairs"] = count(r ? r->pairs : 0);
    j["gram_condition"] = r ? optionalNumber(r->conditionNumber) : nlohmann::json(nullptr);
    j["ridge_condition"] = r ? optionalNumber(r->ridgeConditionNumber) : nlohmann::json(nullptr);
    j["least_squares_form"] = r ? nlohmann::json(r->form) : nlohmann::json(nullptr);
    j["collinear_columns"] =
        r ? columnsJson(r->collinearCount, r->collinearFirst) : nlohmann::json(nullptr);
    j["constant_columns"] =
        r ? columnsJson(r->constantCount, r->constantFirst) : nlohmann::json(nullptr);
    const StabilityHealth* st = stability ? &*stability : nullptr;
    j["state_matrix"] = st ? nlohmann::json(st->matrix) : nlohmann::json(nullptr);
    j["spectral_radius"] = st ? optionalNumber(st->spectralRadius) : nlohmann::json(nullptr);
    j["unstable_modes"] =
        st && st->spectralRadius ? nlohmann::json(st->modesOutside) : nlohmann::json(nullptr);
    if (st && !st->note.empty())
        j["spectral_radius_note"] = st->note;
    nlohmann::json range = nlohmann::json::array();
    for (const ChannelRangeHealth& c : testRange)
        range.push_back({{"channel", c.channel},
                         {"role", c.role},
                         {"fraction_outside", c.fractionOutside},
                         {"max_abs_scaled", optionalNumber(c.maxAbsScaled)},
                         {"samples", c.samples}});
    j["test_outside_range"] = std::move(range);
    j["warnings"] = warnings;
    return j;
}

FitHealth FitHealth::fromJson(const nlohmann::json& j) {
    if (!j.is_object())
        throw InputError("health: expected an object");
    FitHealth h;
    try {
        if (j.contains("columns") && j["columns"].is_number_integer()) {
            RegressionHealth reg;
            reg.pairs = j.value("pairs", Index{0});
            reg.columns = j["columns"].get<Index>();
            reg.rank = j.value("rank", Index{0});
            reg.conditionNumber = numberField(j, "gram_condition");
            reg.ridgeConditionNumber = numberField(j, "ridge_condition");
            reg.form = j.value("least_squares_form", std::string());
            readColumns(j, "collinear_columns", reg.collinearCount, reg.collinearFirst);
            readColumns(j, "constant_columns", reg.constantCount, reg.constantFirst);
            h.regression = std::move(reg);
        }
        if (j.contains("state_matrix") && j["state_matrix"].is_string()) {
            StabilityHealth st;
            st.matrix = j["state_matrix"].get<std::string>();
            st.spectralRadius = numberField(j, "spectral_radius");
            if (j.contains("unstable_modes") && j["unstable_modes"].is_number_integer())
                st.modesOutside = j["unstable_modes"].get<Index>();
            st.note = j.value("spectral_radius_note", std::string());
            h.stability = std::move(st);
        }
        for (const nlohmann::json& c : j.value("test_outside_range", nlohmann::json::array())) {
            ChannelRangeHealth ch;
            ch.channel = c.value("channel", std::string());
            ch.role = c.value("role", std::string());
            ch.fractionOutside = c.value("fraction_outside", 0.0);
            ch.maxAbsScaled = numberField(c, "max_abs_scaled").value_or(HUGE_VAL);
            ch.samples = c.value("samples", Index{0});
            h.testRange.push_back(std::move(ch));
        }
        h.warnings = j.value("warnings", std::vector<std::string>{});
    } catch (const nlohmann::json::exception& e) {
        throw InputError(std::string("health: ") + e.what());
    }
    return h;
}

} // namespace koopman
