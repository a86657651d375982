#pragma once
/// @file MpcInputPolicy.h
/// @brief Koopman MPC (METHOD.md §10) as the Recorder's input source: a closed-loop run on a
/// rig over the serial protocol, in real time. Each `S k` gives y_k and the applied u_k; the
/// controller (core's ControlLoop::decideNext around a KoopmanMpc) plans `U k+1` at once.
#include "serial/InputPolicy.h"

#include "koopman/control/ClosedLoop.h"
#include "koopman/control/ControlLoop.h"

#include <functional>
#include <memory>
#include <string>

namespace kw::serial {

/// The share of the sample period a solve may take on a rig in real time: `S k` leaves the rig
/// at its tick k and `U k+1` must be back before tick k + 1, through the serial line and two
/// schedulers; half of Ts is left for those (docs/control.md "On a rig over a serial port").
inline constexpr double kRealTimeBudgetFraction = 0.5;

/// @brief What a closed-loop run on a port uses.
struct MpcRunSpec {
    koopman::SavedModel model;
    koopman::Reference reference;
    koopman::ControlWeights weights;
    double settle = 10.0;
    double budgetFraction = kRealTimeBudgetFraction;
    /// The run's `recording.control` entry besides the weights and results (model, reference,
    /// rig files and words).
    nlohmann::json details = nlohmann::json::object();
};

class MpcInputPolicy final : public InputPolicy {
public:
    explicit MpcInputPolicy(MpcRunSpec spec);
    ~MpcInputPolicy() override;

    /// Refuses (koopman::InputError) a rig whose channels or sample period are not the
    /// model's, naming the first channel that differs, or a model MPC can not use.
    void begin(const koopman::protocol::RigDescription& rig, std::size_t plannedSamples) override;
    [[nodiscard]] std::vector<double> first() override;
    void recorded(std::uint64_t k, const koopman::protocol::SampleValues& sample) override;
    [[nodiscard]] std::vector<double>
    next(std::uint64_t k, const koopman::protocol::SampleValues& sample) override;
    /// `ref_<output>` per output, in the output's unit.
    [[nodiscard]] koopman::ChannelList extraAux() const override { return refChannels_; }
    [[nodiscard]] std::vector<double> extraAuxAt(std::uint64_t k) const override;
    /// `kind: "control"` and the `control` entry (with the results once finished).
    [[nodiscard]] nlohmann::json annotation(bool finished) const override;

    /// Hears each new plan's predicted outputs (ControlLoop::plannedOutputs) on the recorder's
    /// thread, right after the plan's input is decided: a GUI turns it into a queued signal and
    /// does no numerical work itself. Set it before the run; without one nothing is rolled out.
    using PlanListener = std::function<void(const koopman::PlannedOutputs&)>;
    void setPlanListener(PlanListener listener) { planListener_ = std::move(listener); }

    /// The run so far (valid after begin(); read it once the Recorder is finished).
    [[nodiscard]] koopman::ControlOutcome outcome() const;
    [[nodiscard]] bool begun() const { return loop_ != nullptr; }
    [[nodiscard]] const MpcRunSpec& spec() const { return spec_; }

private:
    MpcRunSpec spec_;
    double ts_ = 0.0;
    koopman::ChannelList refChannels_;
    std::unique_ptr<koopman::KoopmanMpc> mpc_;
    std::unique_ptr<koopman::ControlLoop> loop_;
    PlanListener planListener_;
};

} // namespace kw::serial
