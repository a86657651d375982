#pragma once
/// @file Soft2dRig.h
/// @brief Virtual rig "soft2d": one pneumatic chamber bending a soft finger, read by a flex
/// sensor (equations and parameters: docs/virtual-rigs.md).
#include "koopman/rigs/Rig.h"

#include <array>
#include <optional>
#include <random>

namespace koopman {

/// @brief Every constant of the soft2d model. The mechanics are written per unit of the
/// finger's rotational inertia, so stiffnesses are in 1/s² and the pressure gain in
/// rad/(s²·kPa).
struct Soft2dParameters {
    double samplePeriod = 0.1; ///< s
    int substeps = 10;         ///< RK4 steps per sample

    double dutyMin = 51.2;  ///< counts: the safe working range of the valve
    double dutyMax = 153.6; ///< counts

    // Valve and chamber (see rigphysics::Valve).
    double supplyPressure = 200.0; ///< kPa (gauge)
    double crackingDuty = 40.0;    ///< counts
    double fullScaleDuty = 255.0;  ///< counts
    double fillRate = 3.6;         ///< 1/s
    double ventRate = 5.0;         ///< 1/s
    double volumeGrowth = 0.3;     ///< 1/rad: V/V0 = 1 + volumeGrowth·θ (θ ≥ 0)

    // Finger.
    double pressureGain = 2.8;    ///< rad/(s²·kPa)
    double stiffness = 64.0;      ///< 1/s², elastic k1
    double stiffening = 21.0;     ///< 1/(s²·rad²), strain stiffening k3
    double damping = 9.6;         ///< 1/s
    double creepStiffness = 10.0; ///< 1/s², the viscoelastic (Maxwell) branch
    double creepTime = 1.5;       ///< s, its relaxation time

    // Sensors.
    double angleNoise = 0.3;         ///< deg, standard deviation of the flex sensor
    double angleResolution = 0.25;   ///< deg, one ADC count of the flex sensor
    double angleBacklash = 0.4;      ///< deg, play of the flex sensor's strip
    double pressureNoise = 0.3;      ///< kPa
    double pressureResolution = 0.1; ///< kPa, one ADC count of the pressure sensor

    /// The same rig read by ideal sensors: no noise, no quantization, no backlash.
    [[nodiscard]] Soft2dParameters withoutNoise() const;
    [[nodiscard]] nlohmann::json toJson() const;
};

/// @brief The soft finger: chamber pressure p, bend θ, its rate, and the creep angle θ_v.
class Soft2dRig final : public Rig {
public:
    explicit Soft2dRig(const Soft2dParameters& parameters = {}, std::uint64_t seed = 0);

    [[nodiscard]] std::string name() const override { return "soft2d"; }
    [[nodiscard]] std::string kind() const override { return "virtual-soft2d"; }
    [[nodiscard]] std::string description() const override;
    [[nodiscard]] double samplePeriod() const override { return parameters_.samplePeriod; }
    [[nodiscard]] const std::vector<RigChannel>& inputs() const override { return inputs_; }
    [[nodiscard]] const std::vector<RigChannel>& pressures() const override { return pressures_; }
    [[nodiscard]] const std::vector<RigChannel>& outputs() const override { return outputs_; }
    [[nodiscard]] nlohmann::json parameters() const override { return parameters_.toJson(); }
    [[nodiscard]] const Soft2dParameters& settings() const { return parameters_; }

    void reset(std::uint64_t seed) override;
    [[nodiscard]] RigSample step(const Vector& duties) override;
    [[nodiscard]] RigSample measure() override;
    void vent() override;
    [[nodiscard]] std::uint64_t seed() const override { return seed_; }
    [[nodiscard]] Index sampleIndex() const override { return k_; }

    /// The true (noise-free) state: {p kPa, θ rad, θ' rad/s, θ_v rad}.
    [[nodiscard]] const std::array<double, 4>& state() const { return x_; }

private:
    Soft2dParameters parameters_;
    std::vector<RigChannel> inputs_, pressures_, outputs_;
    std::array<double, 4> x_{};
    double sensorStrip_ = 0.0; ///< deg, where the flex sensor's strip sits inside its play
    std::uint64_t seed_ = 0;
    Index k_ = 0;
    std::optional<RigSample> measured_; ///< sample k_ once measure() read it
    std::mt19937_64 noise_;
};

} // namespace koopman
