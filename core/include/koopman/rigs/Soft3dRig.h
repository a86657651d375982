#pragma once
/// @file Soft3dRig.h
/// @brief Virtual rig "soft3d": three pneumatic chambers 120° apart bending a soft arm, whose
/// tip an IR camera tracks (equations and parameters: docs/virtual-rigs.md).
#include "koopman/rigs/Rig.h"

#include <array>
#include <optional>
#include <random>

namespace koopman {

/// @brief Every constant of the soft3d model. The bending mechanics are written per unit of
/// the arm's inertia, like Soft2dParameters.
struct Soft3dParameters {
    double samplePeriod = 0.1; ///< s
    int substeps = 10;         ///< RK4 steps per sample

    double dutyMin = 51.2;  ///< counts, each chamber
    double dutyMax = 102.4; ///< counts

    // Valves and chambers (one PWM 3/2 valve per chamber, see rigphysics::Valve).
    double supplyPressure = 200.0; ///< kPa (gauge)
    double crackingDuty = 40.0;    ///< counts
    double fullScaleDuty = 255.0;  ///< counts
    double fillRate = 8.0;         ///< 1/s
    double ventRate = 5.0;         ///< 1/s
    double volumeGrowth = 0.3; ///< 1/rad: chamber i's V/V0 = 1 + volumeGrowth·max(0, −β·e_i)
    double firstChamberAngle = 90.0; ///< deg; the others follow at +120° and +240°

    // Arm.
    double pressureGain = 2.0;    ///< rad/(s²·kPa)
    double crossCoupling = 0.003; ///< 1/kPa: chamber i's moment × (1 − χ·Σ_{j≠i} p_j)
    double stiffness = 64.0;      ///< 1/s²
    double stiffening = 20.0;     ///< 1/(s²·rad²)
    double damping = 9.6;         ///< 1/s
    double length = 150.0;        ///< mm, unpressurized
    double elongation = 0.002;    ///< 1/kPa: L = length·(1 + elongation·mean p)

    // IR camera on the arm's axis, below the base, looking at the tip.
    double cameraDistance = 400.0;   ///< mm from the base to the camera
    double pixelSize = 0.5;          ///< mm per pixel in the plane of the resting tip
    double tipNoise = 0.25;          ///< mm, marker centroid noise per axis
    double pressureNoise = 0.3;      ///< kPa
    double pressureResolution = 0.1; ///< kPa

    /// The same rig with ideal sensors: no noise, no pixel or ADC quantization.
    [[nodiscard]] Soft3dParameters withoutNoise() const;
    [[nodiscard]] nlohmann::json toJson() const;
};

/// @brief The soft arm: three chamber pressures and the bending vector β (its magnitude the
/// bend angle, its direction the bending plane) with its rate.
class Soft3dRig final : public Rig {
public:
    explicit Soft3dRig(const Soft3dParameters& parameters = {}, std::uint64_t seed = 0);

    [[nodiscard]] std::string name() const override { return "soft3d"; }
    [[nodiscard]] std::string kind() const override { return "virtual-soft3d"; }
    [[nodiscard]] std::string description() const override;
    [[nodiscard]] double samplePeriod() const override { return parameters_.samplePeriod; }
    [[nodiscard]] const std::vector<RigChannel>& inputs() const override { return inputs_; }
    [[nodiscard]] const std::vector<RigChannel>& pressures() const override { return pressures_; }
    [[nodiscard]] const std::vector<RigChannel>& outputs() const override { return outputs_; }
    [[nodiscard]] nlohmann::json parameters() const override { return parameters_.toJson(); }
    [[nodiscard]] const Soft3dParameters& settings() const { return parameters_; }

    void reset(std::uint64_t seed) override;
    [[nodiscard]] RigSample step(const Vector& duties) override;
    [[nodiscard]] RigSample measure() override;
    void vent() override;
    [[nodiscard]] std::uint64_t seed() const override { return seed_; }
    [[nodiscard]] Index sampleIndex() const override { return k_; }

    /// The true state: {p1, p2, p3 kPa, βx, βy rad, βx', βy' rad/s}.
    [[nodiscard]] const std::array<double, 7>& state() const { return x_; }
    /// Where the camera sees the tip for a state, without noise or quantization (mm).
    [[nodiscard]] std::array<double, 2> cameraTip(const std::array<double, 7>& x) const;

private:
    Soft3dParameters parameters_;
    std::vector<RigChannel> inputs_, pressures_, outputs_;
    std::array<double, 7> x_{};
    std::uint64_t seed_ = 0;
    Index k_ = 0;
    std::optional<RigSample> measured_; ///< sample k_ once measure() read it
    std::mt19937_64 noise_;
};

} // namespace koopman
