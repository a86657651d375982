// What a sweep's cells and result say of themselves: labels, the validation score that ranks
// them, the improvement over the SSM baseline, and the sweep's JSON (CONTRACT.md).
// (Planning and running the sweep is Sweep.cpp.)
#include "koopman/evaluation/Sweep.h"

#include "koopman/evaluation/Improvement.h"

#include <algorithm>
#include <sstream>

namespace koopman {

namespace {

nlohmann::json optionalJson(const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

} // namespace

double SweepStatus::fraction() const {
    if (totalWork > 0.0)
        return std::clamp(doneWork / totalWork, 0.0, 1.0);
    return total > 0 ? double(done) / double(total) : 0.0;
}

std::string SweepCell::label() const {
    std::ostringstream s;
    if (baseline) {
        s << model << " d=" << delays;
    } else {
        s << basis << "/" << model << " degree=" << degree;
        if (ridgeSwept)
            s << " λ=" << ridge;
        s << " d=" << delays;
    }
    return s.str();
}

std::optional<double> SweepCell::validationNrmse() const {
    if (outcome.status == FitStatus::Refused || outcome.status == FitStatus::Failed)
        return std::nullopt;
    if (!outcome.validation || outcome.validation->status != FitStatus::Ok)
        return std::nullopt;
    return outcome.validation->nrmse;
}

const SweepCell* SweepResult::baselineFor(int delays) const {
    for (const auto& c : cells)
        if (c.baseline && c.delays == delays)
            return &c;
    return nullptr;
}

Improvement SweepResult::improvementOf(const SweepCell& cell) const {
    const SweepCell* base = cell.baseline ? nullptr : baselineFor(cell.delays);
    return base ? improvementOverSsm(base->outcome, cell.outcome) : Improvement{};
}

const SweepCell* SweepResult::bestOf(const std::string& basis, const std::string& model,
                                     int delays) const {
    for (const auto& c : cells)
        if (c.best && c.basis == basis && c.model == model && c.delays == delays)
            return &c;
    return nullptr;
}

nlohmann::json SweepResult::cellJson(const SweepCell& cell) const {
    const FitOutcome& o = cell.outcome;
    nlohmann::json j = o.toJson();
    j["best"] = cell.best;
    nlohmann::json v;
    if (o.validation) {
        v = koopman::toJson(*o.validation);
    } else { // the fit itself was refused or failed: there was nothing to validate
        v = {{"status", toString(o.status)}, {"nrmse", nullptr}};
        if (!o.reason.empty())
            v["reason"] = o.reason;
    }
    v["fraction"] = request.validationFraction;
    j["validation"] = std::move(v);
    if (!cell.baseline) {
        const Improvement imp = improvementOf(cell);
        j["improvement_over_ssm"] = baselineFor(cell.delays)
                                        ? nlohmann::json{{"train", optionalJson(imp.train)},
                                                         {"test", optionalJson(imp.test)}}
                                        : nlohmann::json(nullptr);
    }
    return j;
}

nlohmann::json SweepResult::toJson() const {
    nlohmann::json results = nlohmann::json::array();
    nlohmann::json baselines = nlohmann::json::array();
    for (const auto& c : cells) {
        results.push_back(cellJson(c));
        if (c.baseline)
            baselines.push_back(
                {{"model", c.model},
                 {"delays", c.delays},
                 {"order", c.outcome.dims.order ? nlohmann::json(*c.outcome.dims.order)
                                                : nlohmann::json(nullptr)},
                 {"train_nrmse", optionalJson(c.outcome.train.nrmse)},
                 {"test_nrmse", optionalJson(c.outcome.test.nrmse)}});
    }
    return {{"results", std::move(results)},
            {"baseline", std::move(baselines)},
            {"request", koopman::toJson(request)},
            {"cancelled", cancelled},
            {"seconds", seconds}};
}

nlohmann::json toJson(const SweepRequest& r) {
    return {{"bases", r.bases},
            {"models", r.models},
            {"degrees", {r.degreeFrom, r.degreeTo}},
            {"delays", {r.delaysFrom, r.delaysTo}},
            {"ridges", r.ridges},
            {"baseline", r.ssmBaseline ? nlohmann::json(r.baselineModel) : nlohmann::json(nullptr)},
            {"validation_fraction", r.validationFraction},
            {"horizon", r.horizon},
            {"max_memory_bytes", r.maxMemoryBytes},
            {"jobs", r.jobs},
            {"common", r.common.toJson()}};
}

} // namespace koopman
