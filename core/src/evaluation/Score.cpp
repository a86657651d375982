#include "koopman/evaluation/Score.h"

#include "koopman/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace koopman {

namespace {

/// A predicted scaled output beyond this is a blown-up simulation (METHOD.md §7).
constexpr double kDivergenceBound = 1e6;

/// Running sums of one pooled NRMSE: per output the squared error, the measured extremes,
/// and the number of samples. Pooling by sums is exact (the NRMSE of the concatenation) and
/// needs no copy of the rows.
class NrmseAccumulator {
public:
    void add(const Matrix& measured, const Matrix& predicted, Index first, Index last) {
        const Index n = measured.cols();
        if (sse_.size() == 0) {
            sse_ = Vector::Zero(n);
            min_ = Vector::Constant(n, std::numeric_limits<double>::infinity());
            max_ = Vector::Constant(n, -std::numeric_limits<double>::infinity());
        }
        for (Index k = first; k <= last; ++k) {
            for (Index j = 0; j < n; ++j) {
                const double y = measured(k, j);
                const double e = y - predicted(k, j);
                sse_(j) += e * e;
                min_(j) = std::min(min_(j), y);
                max_(j) = std::max(max_(j), y);
            }
        }
        count_ += std::max<Index>(0, last - first + 1);
    }

    [[nodiscard]] Index count() const { return count_; }

    /// NRMSE_j, null where the measured range is 0 (or nothing was scored).
    [[nodiscard]] std::vector<std::optional<double>> perOutput(Index outputs) const {
        std::vector<std::optional<double>> result(static_cast<std::size_t>(outputs));
        if (count_ == 0)
            return result;
        for (Index j = 0; j < outputs; ++j) {
            const double range = max_(j) - min_(j);
            if (range > 0.0)
                result[static_cast<std::size_t>(j)] =
                    std::sqrt(sse_(j) / static_cast<double>(count_)) / range;
        }
        return result;
    }

private:
    Vector sse_;
    Vector min_;
    Vector max_;
    Index count_ = 0;
};

/// The first scored row k in [first, last] whose prediction is non-finite or beyond the
/// divergence bound; -1 when none. Catches a model that did not flag its own blow-up.
Index firstBlownUpRow(const Matrix& predicted, Index first, Index last) {
    for (Index k = first; k <= last; ++k)
        for (Index j = 0; j < predicted.cols(); ++j) {
            const double v = predicted(k, j);
            if (!std::isfinite(v) || std::abs(v) > kDivergenceBound)
                return k;
        }
    return -1;
}

struct RunAccumulator {
    std::string name;
    NrmseAccumulator sums;
    Index samples = 0;
    bool diverged = false;
};

std::string outputLabel(Index j) { return "output " + std::to_string(j + 1); }

} // namespace

const char* toString(FitStatus s) {
    switch (s) {
    case FitStatus::Ok: return "ok";
    case FitStatus::Diverged: return "diverged";
    case FitStatus::Refused: return "refused";
    case FitStatus::Failed: return "failed";
    }
    return "failed";
}

PartSetScore scoreTrajectories(const std::vector<Part>& scaledParts,
                               const std::vector<Trajectory>& trajectories, Index firstScored,
                               int horizon) {
    if (trajectories.size() != scaledParts.size())
        throw NumericalError("scoring: " + std::to_string(trajectories.size()) +
                             " trajectories for " + std::to_string(scaledParts.size()) + " parts");
    PartSetScore score;
    score.horizon = horizon;
    NrmseAccumulator pooled;
    std::vector<RunAccumulator> runs; // in order of first appearance (run order)
    Index outputs = 0;

    for (std::size_t i = 0; i < scaledParts.size(); ++i) {
        const Part& part = scaledParts[i];
        const Trajectory& traj = trajectories[i];
        outputs = part.y.cols();
        if (traj.y.rows() != part.y.rows() || traj.y.cols() != part.y.cols())
            throw NumericalError("scoring run '" + part.run + "' (part from row " +
                                 std::to_string(part.firstRow) + "): the model predicted " +
                                 std::to_string(traj.y.rows()) + " x " +
                                 std::to_string(traj.y.cols()) + " values for a part of " +
                                 std::to_string(part.y.rows()) + " x " +
                                 std::to_string(part.y.cols()));
        auto run = std::find_if(runs.begin(), runs.end(),
                                [&](const RunAccumulator& r) { return r.name == part.run; });
        if (run == runs.end()) {
            runs.push_back(RunAccumulator{part.run, {}, 0, false});
            run = runs.end() - 1;
        }
        const Index last = part.samples() - 1;
        if (firstScored > last)
            continue; // too short to score: contributes no sample
        // Samples are counted even when the part diverged: the count says what was asked.
        const Index scored = last - firstScored + 1;
        score.samples += scored;
        run->samples += scored;
        const bool blewUp = traj.diverged || firstBlownUpRow(traj.y, firstScored, last) >= 0;
        if (blewUp) {
            run->diverged = true;
            score.status = FitStatus::Diverged;
            continue;
        }
        run->sums.add(part.y, traj.y, firstScored, last);
        pooled.add(part.y, traj.y, firstScored, last);
    }

    if (score.status != FitStatus::Diverged) {
        score.perOutput = pooled.perOutput(outputs);
        score.nrmse = combinedNrmse(score.perOutput);
        if (pooled.count() > 0)
            for (Index j = 0; j < outputs; ++j)
                if (!score.perOutput[static_cast<std::size_t>(j)])
                    score.warnings.push_back(
                        outputLabel(j) + " has no NRMSE: its measured range over the " +
                        std::to_string(pooled.count()) + " scored samples is 0");
    }
    for (const RunAccumulator& r : runs) {
        RunScore rs;
        rs.name = r.name;
        rs.samples = r.samples;
        if (r.diverged) {
            rs.status = FitStatus::Diverged;
        } else {
            rs.perOutput = r.sums.perOutput(outputs);
            rs.nrmse = combinedNrmse(rs.perOutput);
        }
        score.perRun.push_back(std::move(rs));
    }
    return score;
}

PartSetScore scoreFreeRun(const Model& model, const std::vector<Part>& scaledParts) {
    std::vector<Trajectory> trajectories;
    trajectories.reserve(scaledParts.size());
    for (const Part& part : scaledParts)
        trajectories.push_back(model.simulate(part));
    // Also for the SSM, which simulates from k = 0: scored on the rows the Koopman models
    // with the same d are scored on, so the numbers compare (METHOD.md §7).
    return scoreTrajectories(scaledParts, trajectories, model.config().delays + 1, 0);
}

PartSetScore scoreAhead(const Model& model, const std::vector<Part>& scaledParts, int horizon) {
    if (horizon < 1)
        throw InputError("horizon: expected an integer >= 1, got " + std::to_string(horizon));
    std::vector<Trajectory> trajectories;
    trajectories.reserve(scaledParts.size());
    for (const Part& part : scaledParts)
        trajectories.push_back(model.predictAhead(part, horizon));
    return scoreTrajectories(scaledParts, trajectories, model.config().delays + horizon, horizon);
}

std::vector<std::optional<double>> nrmsePerOutput(const Matrix& measured, const Matrix& predicted) {
    if (measured.rows() != predicted.rows() || measured.cols() != predicted.cols())
        throw NumericalError("NRMSE: measured is " + std::to_string(measured.rows()) + " x " +
                             std::to_string(measured.cols()) + " but predicted is " +
                             std::to_string(predicted.rows()) + " x " +
                             std::to_string(predicted.cols()));
    NrmseAccumulator sums;
    if (measured.rows() > 0)
        sums.add(measured, predicted, 0, measured.rows() - 1);
    return sums.perOutput(measured.cols());
}

std::optional<double> combinedNrmse(const std::vector<std::optional<double>>& per) {
    double sum = 0.0;
    bool any = false;
    for (const auto& v : per)
        if (v) {
            sum += *v * *v;
            any = true;
        }
    if (!any)
        return std::nullopt;
    return std::sqrt(sum);
}

namespace {

nlohmann::json optionalNumber(const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json perOutputJson(FitStatus status, const std::vector<std::optional<double>>& per) {
    if (status == FitStatus::Diverged || status == FitStatus::Refused ||
        status == FitStatus::Failed)
        return nullptr;
    nlohmann::json a = nlohmann::json::array();
    for (const auto& v : per)
        a.push_back(optionalNumber(v));
    return a;
}

} // namespace

nlohmann::json toJson(const PartSetScore& score) {
    nlohmann::json j;
    if (score.horizon > 0)
        j["horizon"] = score.horizon;
    j["status"] = toString(score.status);
    j["nrmse"] = optionalNumber(score.nrmse);
    j["nrmse_per_output"] = perOutputJson(score.status, score.perOutput);
    j["samples"] = score.samples;
    nlohmann::json runs = nlohmann::json::array();
    for (const RunScore& r : score.perRun)
        runs.push_back({{"name", r.name},
                        {"status", toString(r.status)},
                        {"nrmse", optionalNumber(r.nrmse)},
                        {"nrmse_per_output", perOutputJson(r.status, r.perOutput)},
                        {"samples", r.samples}});
    j["per_run"] = std::move(runs);
    if (!score.warnings.empty())
        j["warnings"] = score.warnings;
    return j;
}

} // namespace koopman
