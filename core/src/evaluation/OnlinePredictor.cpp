#include "koopman/evaluation/OnlinePredictor.h"

#include "koopman/Error.h"
#include "koopman/data/Part.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

namespace koopman {

RunningNrmse::RunningNrmse(Index outputs)
    : sse_(Vector::Zero(outputs)), lo_(Vector::Zero(outputs)), hi_(Vector::Zero(outputs)) {}

void RunningNrmse::add(const Vector& measured, const Vector& predicted) {
    const Vector e = measured - predicted;
    sse_ += e.cwiseProduct(e);
    if (count_ == 0) {
        lo_ = measured;
        hi_ = measured;
    } else {
        lo_ = lo_.cwiseMin(measured);
        hi_ = hi_.cwiseMax(measured);
    }
    ++count_;
}

std::vector<std::optional<double>> RunningNrmse::perOutput() const {
    std::vector<std::optional<double>> out(static_cast<std::size_t>(sse_.size()));
    if (count_ == 0)
        return out;
    for (Index j = 0; j < sse_.size(); ++j) {
        const double range = hi_(j) - lo_(j);
        if (range > 0.0) // §7: an output with a measured range of 0 has no NRMSE
            out[std::size_t(j)] = std::sqrt(sse_(j) / static_cast<double>(count_)) / range;
    }
    return out;
}

OnlinePredictor::OnlinePredictor(SavedModel saved, int horizon)
    : saved_(std::move(saved)), horizon_(horizon), delays_(0) {
    if (!saved_.model)
        throw InputError("online prediction: no model");
    delays_ = saved_.model->config().delays; // the model's own d, whatever the envelope says
    if (saved_.modelId == "ssm")
        throw RefusedError("model 'ssm': the live overlay relifts the model from the measured "
                           "outputs every sample, and the SSM has no lifted state to relift "
                           "(choose a Koopman model)");
    if (horizon_ < 1 || horizon_ > 10000)
        throw InputError("online prediction: horizon must be 1..10000 samples (got " +
                         std::to_string(horizon_) + ")");
    if (delays_ < 0)
        throw InputError("online prediction: the model's delays are negative");
    reset();
}

void OnlinePredictor::cut() {
    sample_ = 0;
    u_.clear();
    y_.clear();
}

void OnlinePredictor::reset() {
    cut();
    const auto n = static_cast<Index>(saved_.outputs.size());
    oneStepScore_ = RunningNrmse(n);
    hStepScore_ = RunningNrmse(n);
}

OnlinePrediction OnlinePredictor::push(const Vector& u, const Vector& y) {
    const auto m = static_cast<Index>(saved_.inputs.size());
    const auto n = static_cast<Index>(saved_.outputs.size());
    if (u.size() != m || y.size() != n)
        throw InputError("online prediction: a sample has " + std::to_string(u.size()) +
                         " inputs and " + std::to_string(y.size()) + " outputs, the model " +
                         std::to_string(m) + " and " + std::to_string(n));
    // Scaled as the model was fitted (METHOD.md §2), one row at a time.
    u_.push_back(saved_.scaling.scaleInputs(u.transpose()).row(0).transpose());
    y_.push_back(saved_.scaling.scaleOutputs(y.transpose()).row(0).transpose());
    const std::size_t keep = static_cast<std::size_t>(delays_ + std::max(horizon_, 1) + 1);
    while (u_.size() > keep) {
        u_.pop_front();
        y_.pop_front();
    }

    OnlinePrediction out;
    out.sample = sample_++;
    if (out.sample >= delays_ + 1)
        out.oneStep = predictNewest(1);
    if (out.sample >= delays_ + horizon_)
        out.hStep = predictNewest(horizon_);
    if (out.oneStep)
        oneStepScore_.add(y, *out.oneStep);
    if (out.hStep)
        hStepScore_.add(y, *out.hStep);
    out.oneStepNrmse = oneStepScore_.perOutput();
    out.hStepNrmse = hStepScore_.perOutput();
    return out;
}

std::optional<Vector> OnlinePredictor::predictNewest(int steps) const {
    // A part of exactly d + steps + 1 rows, the newest last: predictAhead's only start is
    // j = d, and its only predicted row, K − 1, is the newest sample — the model's own code
    // for the relifting, the steps and the divergence rule.
    const Index rows = delays_ + steps + 1;
    const Index m = static_cast<Index>(saved_.inputs.size());
    const Index n = static_cast<Index>(saved_.outputs.size());
    Part part;
    part.run = "live";
    part.t = Vector::LinSpaced(rows, 0.0, static_cast<double>(rows - 1));
    part.u.resize(rows, m);
    part.y.resize(rows, n);
    const std::size_t first = y_.size() - static_cast<std::size_t>(rows);
    for (Index r = 0; r < rows; ++r) {
        part.u.row(r) = u_[first + std::size_t(r)].transpose();
        part.y.row(r) = y_[first + std::size_t(r)].transpose();
    }
    const Trajectory t = saved_.model->predictAhead(part, steps);
    if (t.diverged)
        return std::nullopt;
    return saved_.scaling.unscaleOutputs(t.y.row(rows - 1)).row(0).transpose();
}

namespace {

void compare(const ChannelList& expected, const ChannelList& actual, const std::string& kind) {
    if (expected.size() != actual.size())
        throw InputError("the model was fitted on " + std::to_string(expected.size()) + " " + kind +
                         " channel(s) but the rig has " + std::to_string(actual.size()));
    for (std::size_t i = 0; i < expected.size(); ++i)
        if (expected[i].name != actual[i].name)
            throw InputError(kind + " channel " + std::to_string(i + 1) + ": the model expects '" +
                             expected[i].name + "' but the rig has '" + actual[i].name + "'");
}

} // namespace

void checkRigMatchesModel(const SavedModel& saved, const ChannelList& inputs,
                          const ChannelList& outputs, double samplePeriod) {
    compare(saved.inputs, inputs, "input");
    compare(saved.outputs, outputs, "output");
    // A model saved before sample periods were recorded (0) cannot be checked; any other
    // difference beyond rounding of the printed Ts is a different rig setting.
    if (saved.samplePeriod > 0.0 &&
        std::abs(saved.samplePeriod - samplePeriod) > 1e-9 * std::max(1.0, samplePeriod)) {
        std::ostringstream text;
        text << "sample period: the model was fitted at Ts = " << saved.samplePeriod
             << " s but the rig samples at Ts = " << samplePeriod << " s";
        throw InputError(text.str());
    }
}

} // namespace koopman
