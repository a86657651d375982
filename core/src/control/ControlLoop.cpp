#include "koopman/control/ControlLoop.h"

#include "koopman/Error.h"
#include "koopman/evaluation/Score.h"

#include <algorithm>
#include <cmath>

namespace koopman {
namespace {

double percentile(std::vector<double> sorted, double fraction) {
    if (sorted.empty())
        return 0.0;
    std::sort(sorted.begin(), sorted.end());
    // Nearest rank: the smallest value with at least `fraction` of the samples at or below it.
    const auto rank =
        static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(sorted.size())));
    return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

double median(std::vector<double> v) {
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t h = v.size() / 2;
    return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

std::vector<double> toStd(const Vector& v) {
    return {v.data(), v.data() + v.size()};
}

} // namespace

std::vector<std::optional<double>> trackingNrmsePerOutput(const Matrix& y, const Matrix& r,
                                                          Index first) {
    const Index count = std::max<Index>(0, y.rows() - first);
    if (count == 0)
        return std::vector<std::optional<double>>(static_cast<std::size_t>(y.cols()));
    // §7's NRMSE divides by the range of its first argument: the reference here.
    return nrmsePerOutput(r.bottomRows(count), y.bottomRows(count));
}

ControlLoop::ControlLoop(const SavedModel& saved, KoopmanMpc& mpc, const Reference& reference,
                         std::vector<RigChannel> inputs, Index samples)
    : saved_(saved), mpc_(mpc), reference_(reference), inputs_(std::move(inputs)) {
    const LiftedPredictor& model = mpc.predictor();
    const Index n = model.c.rows(), m = model.b.cols(), d = model.embedding.delays;
    if (reference.values.cols() != n)
        throw InputError("the reference has " + std::to_string(reference.values.cols()) +
                         " outputs, the model " + std::to_string(n));
    if (reference.samples() < 1)
        throw InputError("the reference has no samples");
    if (samples <= d)
        throw InputError("a control run needs more than d = " + std::to_string(d) + " samples");
    if (static_cast<Index>(inputs_.size()) != m)
        throw InputError("the rig has " + std::to_string(inputs_.size()) +
                         " input channels, the model " + std::to_string(m));
    y_ = Matrix::Zero(samples, n);
    u_ = Matrix::Zero(samples, m);
    yPhysical_ = Matrix::Zero(samples, n);
    seen_.assign(static_cast<std::size_t>(samples), 0);
    mpc_.restart();
    planFirst_ = -1;
}

Vector ControlLoop::restDuties() const {
    Vector rest(static_cast<Index>(inputs_.size()));
    for (std::size_t i = 0; i < inputs_.size(); ++i)
        rest(static_cast<Index>(i)) = inputs_[i].min;
    return rest;
}

Vector ControlLoop::referenceAt(Index k) const {
    return reference_.at(k).transpose();
}

void ControlLoop::measured(Index k, const Vector& outputs) {
    if (k < 0 || k >= samples())
        throw InputError("control: sample " + std::to_string(k) + " is outside the run's " +
                         std::to_string(samples()) + " samples");
    yPhysical_.row(k) = outputs.transpose();
    y_.row(k) = saved_.scaling.scaleOutputs(yPhysical_.row(k));
    if (!seen_[static_cast<std::size_t>(k)])
        order_.push_back(k);
    seen_[static_cast<std::size_t>(k)] = 1;
}

void ControlLoop::applied(Index k, const Vector& duties) {
    u_.row(k) = saved_.scaling.scaleInputs(duties.transpose());
}

bool ControlLoop::known(Index from, Index to) const {
    for (Index j = std::max<Index>(from, 0); j <= to; ++j)
        if (!seen_[static_cast<std::size_t>(j)])
            return false;
    return from >= 0;
}

Vector ControlLoop::physical(const Vector& scaledInput) const {
    Matrix duties = saved_.scaling.unscaleInputs(scaledInput.transpose());
    // Unscaling may leave a bound by a rounding error; the rig would flag that as a clamp, so
    // the plan's own bounds are applied in the rig's units.
    Vector out(duties.cols());
    for (Index i = 0; i < duties.cols(); ++i)
        out(i) = std::clamp(duties(0, i), inputs_[std::size_t(i)].min,
                            inputs_[std::size_t(i)].max);
    return out;
}

void ControlLoop::count(const MpcDecision& decision) {
    solveMs_.push_back(1e3 * decision.solveSeconds);
    late_ += decision.late ? 1 : 0;
}

Vector ControlLoop::decideAt(Index k, const Vector& outputs) {
    measured(k, outputs);
    const Index d = mpc_.predictor().embedding.delays;
    Vector previous = k > 0 ? Vector(u_.row(k - 1).transpose())
                            : Vector(saved_.scaling.scaleInputs(restDuties().transpose())
                                         .row(0)
                                         .transpose());
    if (k < d)
        return physical(previous);
    const Vector z = mpc_.relift(y_, u_, k);
    const MpcDecision decision = mpc_.decide(
        z, saved_.scaling.scaleOutputs(reference_.preview(k, mpc_.settings().horizon)),
        previous);
    count(decision);
    keepPlan(k, z, decision);
    return physical(decision.u);
}

void ControlLoop::record(Index k, const Vector& outputs, const Vector& applied) {
    measured(k, outputs);
    this->applied(k, applied);
}

Vector ControlLoop::decideNext(Index k) {
    if (k < 0 || k >= samples() || !seen_[static_cast<std::size_t>(k)])
        throw InputError("control: sample " + std::to_string(k) + " was not recorded");
    const Index d = mpc_.predictor().embedding.delays;
    const Vector uk = u_.row(k).transpose();
    // ζ_k needs y_{k−d} … y_k and u_{k−d} … u_{k−1}; z_{k+1} also needs u_k (given).
    if (k < d || !known(k - d, k))
        return k < d ? restDuties() : physical(uk);
    const LiftedPredictor& model = mpc_.predictor();
    const Vector next = model.step(mpc_.relift(y_, u_, k), uk);
    const MpcDecision decision = mpc_.decide(
        next, saved_.scaling.scaleOutputs(reference_.preview(k + 1, mpc_.settings().horizon)),
        uk);
    count(decision);
    keepPlan(k + 1, next, decision);
    return physical(decision.u);
}

void ControlLoop::keepPlan(Index first, const Vector& start, const MpcDecision& decision) {
    planFirst_ = first;
    planStart_ = start;
    plan_ = decision.plan;
}

PlannedOutputs ControlLoop::plannedOutputs() const {
    PlannedOutputs out;
    if (planFirst_ < 0)
        return out;
    const LiftedPredictor& model = mpc_.predictor();
    const Index m = model.b.cols(), horizon = plan_.size() / m;
    Matrix scaled(horizon + 1, model.c.rows());
    Vector z = planStart_;
    scaled.row(0) = (model.c * z).transpose();
    for (Index j = 0; j < horizon; ++j) {
        z = model.step(z, plan_.segment(j * m, m));
        scaled.row(j + 1) = (model.c * z).transpose();
    }
    out.first = planFirst_;
    out.outputs = saved_.scaling.unscaleOutputs(scaled);
    return out;
}

ControlOutcome ControlLoop::outcome(double settle, double ts) const {
    ControlOutcome outcome;
    const auto first = static_cast<Index>(std::ceil(settle / ts - 1e-9));
    std::vector<Index> rows(order_);
    std::sort(rows.begin(), rows.end());
    const Index n = y_.cols();
    Matrix y(static_cast<Index>(rows.size()), n), r(static_cast<Index>(rows.size()), n);
    Index firstScored = static_cast<Index>(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        y.row(Index(i)) = yPhysical_.row(rows[i]);
        r.row(Index(i)) = reference_.at(rows[i]);
        if (rows[i] >= first && firstScored == static_cast<Index>(rows.size()))
            firstScored = static_cast<Index>(i);
    }
    outcome.samples = static_cast<Index>(rows.size());
    outcome.scored = outcome.samples - firstScored;
    outcome.perOutput = trackingNrmsePerOutput(y, r, firstScored);
    const bool allScored = std::all_of(outcome.perOutput.begin(), outcome.perOutput.end(),
                                       [](const std::optional<double>& v) { return bool(v); });
    outcome.trackingNrmse = allScored ? combinedNrmse(outcome.perOutput) : std::nullopt;
    outcome.solves = static_cast<Index>(solveMs_.size());
    outcome.medianMs = median(solveMs_);
    outcome.p99Ms = percentile(solveMs_, 0.99);
    outcome.maxMs = solveMs_.empty() ? 0.0 : *std::max_element(solveMs_.begin(), solveMs_.end());
    outcome.lateSolves = late_;
    return outcome;
}

nlohmann::json ControlLoop::entry(const nlohmann::json& details, double settle,
                                  const ControlOutcome* outcome) const {
    const MpcSettings& settings = mpc_.settings();
    nlohmann::json control = details;
    control["horizon"] = settings.horizon;
    control["q"] = toStd(settings.q);
    control["r"] = toStd(settings.r);
    control["s"] = toStd(settings.s);
    control["qp"] = toString(settings.algorithm);
    if (settings.yMin.size() > 0) {
        // In the outputs' units, as the user gave them; null for a side without a bound.
        nlohmann::json lo = nlohmann::json::array(), hi = nlohmann::json::array();
        for (Index j = 0; j < settings.yMin.size(); ++j) {
            const ChannelScale& c = saved_.scaling.outputs()[std::size_t(j)];
            const auto physical = [&](double v) {
                return std::isfinite(v) ? nlohmann::json(v * c.half + c.center) : nlohmann::json();
            };
            lo.push_back(physical(settings.yMin(j)));
            hi.push_back(physical(settings.yMax(j)));
        }
        control["output_min"] = lo;
        control["output_max"] = hi;
    }
    control["settle"] = settle;
    if (outcome) {
        control["tracking_nrmse"] =
            outcome->trackingNrmse ? nlohmann::json(*outcome->trackingNrmse) : nlohmann::json();
        control["late_solves"] = outcome->lateSolves;
    }
    return control;
}

} // namespace koopman
