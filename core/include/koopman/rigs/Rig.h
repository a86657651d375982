#pragma once
/// @file Rig.h
/// @brief A virtual soft-robot rig: duty cycles in, chamber pressures and outputs out, one
/// sample period at a time — what the firmware of shared/PROTOCOL.md does on the real rig.
#include "koopman/Types.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace koopman {

/// @brief One channel of a rig with its working range (the `CH` line of PROTOCOL.md).
/// For inputs the range is the safe duty range (duties outside it are clamped); for
/// pressures and outputs it is the range the rig can report.
struct RigChannel {
    std::string name;
    std::string unit;
    double min = 0.0;
    double max = 0.0;
};

/// @brief What one sample of a rig reports (PROTOCOL.md `S` line).
struct RigSample {
    double t = 0.0;       ///< the rig's own time of the sample, k·Ts (s)
    Vector duties;        ///< the duties applied during this sample, after clamping (m)
    Vector pressures;     ///< measured chamber pressures (m, kPa)
    Vector outputs;       ///< measured outputs (n)
    bool clamped = false; ///< a requested duty was outside its channel's range
};

/// @brief An abstract simulated rig, deterministic for a seed.
///
/// Sample k is measured at t_k = k·Ts, then the duties of sample k act on the rig during
/// [t_k, t_{k+1}): the outputs of a sample never depend on its own duties, as on a real rig
/// whose sensors are read at the start of the tick.
class Rig {
public:
    virtual ~Rig() = default;

    /// Short name, as in `koopman-cli simulate NAME` and the `RIG name=` field ("soft2d").
    [[nodiscard]] virtual std::string name() const = 0;
    /// The session's rig kind ("virtual-soft2d").
    [[nodiscard]] virtual std::string kind() const = 0;
    /// One sentence for session.json and the GUI.
    [[nodiscard]] virtual std::string description() const = 0;
    [[nodiscard]] virtual double samplePeriod() const = 0;
    [[nodiscard]] virtual const std::vector<RigChannel>& inputs() const = 0;
    [[nodiscard]] virtual const std::vector<RigChannel>& pressures() const = 0;
    [[nodiscard]] virtual const std::vector<RigChannel>& outputs() const = 0;
    /// Every physical and sensor parameter, for session.json (docs/virtual-rigs.md).
    [[nodiscard]] virtual nlohmann::json parameters() const = 0;

    /// Back to rest (chambers vented, body straight and still), time and sample index 0,
    /// sensor noise restarted from `seed`.
    virtual void reset(std::uint64_t seed) = 0;
    /// Measures sample k, then advances the rig by one sample period under `duties`
    /// (clamped to the input ranges). Throws InputError for a wrong number of duties or a
    /// non-finite duty.
    [[nodiscard]] virtual RigSample step(const Vector& duties) = 0;
    /// Measures sample k (outputs and pressures from the state at t_k; `duties` left empty)
    /// without advancing. The next step() reports this same reading, so the noise stream is
    /// the one step() alone draws. What a lock-step controller needs: y_k before it picks u_k.
    [[nodiscard]] virtual RigSample measure() = 0;
    /// The safe state of PROTOCOL.md: valves closed, chambers vented, the body back at rest.
    /// Keeps the clock and the noise stream running (unlike reset).
    virtual void vent() = 0;

    [[nodiscard]] virtual std::uint64_t seed() const = 0;
    /// Index of the next sample step() will measure.
    [[nodiscard]] virtual Index sampleIndex() const = 0;
};

/// The built-in virtual rigs: "soft2d" and "soft3d".
[[nodiscard]] std::vector<std::string> virtualRigNames();
/// Makes a built-in virtual rig with its default parameters, reset to `seed`. Throws
/// InputError naming the known rigs for an unknown name.
[[nodiscard]] std::unique_ptr<Rig> makeVirtualRig(const std::string& name, std::uint64_t seed);

} // namespace koopman
