#pragma once
/// @file InputPolicy.h
/// @brief Where the Recorder's `U` lines come from: METHOD.md §9's excitation (a recording) or
/// a controller (a closed-loop run, MpcInputPolicy). The Recorder keeps the protocol, the
/// timing, SAFE and the store; a policy only says which duties the next sample gets.
#include "koopman/data/Channel.h"
#include "koopman/protocol/RigDescription.h"
#include "koopman/rigs/Excitation.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <vector>

namespace kw::serial {

/// @brief The inputs of one run. Called on the Recorder's thread only: begin() once the rig is
/// known, then first(), then next() as each sample arrives.
class InputPolicy {
public:
    virtual ~InputPolicy() = default;
    /// The run is about to begin on `rig` for `plannedSamples` samples: nothing is written and
    /// START is not sent yet. Throws (koopman::InputError) to refuse the rig, the message naming
    /// what does not fit (a channel, the sample period).
    virtual void begin(const koopman::protocol::RigDescription& rig,
                       std::size_t plannedSamples) = 0;
    /// The duties of sample 0 (`U 0`, sent before START).
    [[nodiscard]] virtual std::vector<double> first() = 0;
    /// Sample k was recorded (the duties the rig applied during it, its pressures and
    /// outputs); called for every recorded sample, the last one too.
    virtual void recorded(std::uint64_t /*k*/, const koopman::protocol::SampleValues& /*sample*/) {}
    /// After recorded(k, …), unless k is the last planned sample: the duties for sample
    /// k + 1. Computed while the rig's next period runs.
    [[nodiscard]] virtual std::vector<double>
    next(std::uint64_t k, const koopman::protocol::SampleValues& sample) = 0;
    /// Aux channels recorded after the pressures (none by default).
    [[nodiscard]] virtual koopman::ChannelList extraAux() const { return {}; }
    /// Their values at sample k.
    [[nodiscard]] virtual std::vector<double> extraAuxAt(std::uint64_t /*k*/) const { return {}; }
    /// The run's `excitation` entry (null: none).
    [[nodiscard]] virtual nlohmann::json excitationEntry() const { return nullptr; }
    /// Fields for the run's `recording` entry (RecordingStore::annotate): at the start, and
    /// with `finished` once more when the run ends (results). Empty: nothing.
    [[nodiscard]] virtual nlohmann::json annotation(bool /*finished*/) const {
        return nlohmann::json::object();
    }
};

/// @brief METHOD.md §9's excitation, evaluated at the rig time of each sample, t = k·ts (a
/// product, never a running sum). Levels in [lo, hi], by default each `in` channel's MIN…MAX.
class ExcitationPolicy final : public InputPolicy {
public:
    ExcitationPolicy(std::optional<double> lo, std::optional<double> hi, double transition,
                     std::uint64_t seed);
    void begin(const koopman::protocol::RigDescription& rig, std::size_t plannedSamples) override;
    [[nodiscard]] std::vector<double> first() override;
    [[nodiscard]] std::vector<double>
    next(std::uint64_t k, const koopman::protocol::SampleValues& sample) override;
    [[nodiscard]] nlohmann::json excitationEntry() const override { return entry_; }

private:
    [[nodiscard]] std::vector<double> at(std::uint64_t k) const;

    std::optional<double> lo_, hi_;
    double transition_;
    std::uint64_t seed_;
    double ts_ = 0.0;
    std::optional<koopman::Excitation> excitation_;
    nlohmann::json entry_;
};

} // namespace kw::serial
