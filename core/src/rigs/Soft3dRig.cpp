#include "koopman/rigs/Soft3dRig.h"

#include "RigPhysics.h"
#include "RigValidation.h"

#include <cmath>

namespace koopman {
namespace {

constexpr double kRadPerDeg = M_PI / 180.0;

void validate(const Soft3dParameters& p) {
    using rigvalidation::requireNonNegative;
    using rigvalidation::requirePositive;
    const char* rig = "soft3d";
    requirePositive(rig, "samplePeriod", p.samplePeriod);
    requirePositive(rig, "substeps", p.substeps);
    rigvalidation::requireRange(rig, "dutyMin", p.dutyMin, "dutyMax", p.dutyMax);
    rigvalidation::requireRange(rig, "crackingDuty", p.crackingDuty, "fullScaleDuty",
                                p.fullScaleDuty);
    requirePositive(rig, "supplyPressure", p.supplyPressure);
    requirePositive(rig, "fillRate", p.fillRate);
    requirePositive(rig, "ventRate", p.ventRate);
    requireNonNegative(rig, "volumeGrowth", p.volumeGrowth);
    if (!std::isfinite(p.firstChamberAngle))
        throw InputError("soft3d: parameter firstChamberAngle must be finite");
    requireNonNegative(rig, "pressureGain", p.pressureGain);
    requireNonNegative(rig, "crossCoupling", p.crossCoupling);
    requirePositive(rig, "stiffness", p.stiffness);
    requireNonNegative(rig, "stiffening", p.stiffening);
    requirePositive(rig, "damping", p.damping);
    requirePositive(rig, "length", p.length);
    requireNonNegative(rig, "elongation", p.elongation);
    // The tip must stay in front of the camera even at full supply pressure.
    const double longest = p.length * (1.0 + p.elongation * p.supplyPressure);
    if (!(p.cameraDistance > longest))
        throw InputError(
            "soft3d: parameter cameraDistance (" + rigvalidation::number(p.cameraDistance) +
            " mm) must exceed the longest arm (" + rigvalidation::number(longest) + " mm)");
    requireNonNegative(rig, "pixelSize", p.pixelSize);
    requireNonNegative(rig, "tipNoise", p.tipNoise);
    requireNonNegative(rig, "pressureNoise", p.pressureNoise);
    requireNonNegative(rig, "pressureResolution", p.pressureResolution);
}

} // namespace

Soft3dParameters Soft3dParameters::withoutNoise() const {
    Soft3dParameters p = *this;
    p.pixelSize = p.tipNoise = p.pressureNoise = p.pressureResolution = 0.0;
    return p;
}

nlohmann::json Soft3dParameters::toJson() const {
    return {{"sample_period", samplePeriod},
            {"substeps", substeps},
            {"duty_min", dutyMin},
            {"duty_max", dutyMax},
            {"supply_pressure", supplyPressure},
            {"cracking_duty", crackingDuty},
            {"full_scale_duty", fullScaleDuty},
            {"fill_rate", fillRate},
            {"vent_rate", ventRate},
            {"volume_growth", volumeGrowth},
            {"first_chamber_angle", firstChamberAngle},
            {"pressure_gain", pressureGain},
            {"cross_coupling", crossCoupling},
            {"stiffness", stiffness},
            {"stiffening", stiffening},
            {"damping", damping},
            {"length", length},
            {"elongation", elongation},
            {"camera_distance", cameraDistance},
            {"pixel_size", pixelSize},
            {"tip_noise", tipNoise},
            {"pressure_noise", pressureNoise},
            {"pressure_resolution", pressureResolution}};
}

Soft3dRig::Soft3dRig(const Soft3dParameters& parameters, std::uint64_t seed)
    : parameters_(parameters) {
    validate(parameters_);
    for (int i = 1; i <= 3; ++i) {
        const std::string n = std::to_string(i);
        inputs_.push_back({"duty" + n, "counts", parameters_.dutyMin, parameters_.dutyMax});
        pressures_.push_back({"chamber" + n, "kPa", 0.0, parameters_.supplyPressure});
    }
    // The tip can not leave a circle of the longest arm's radius.
    const double reach =
        parameters_.length * (1.0 + parameters_.elongation * parameters_.supplyPressure);
    outputs_ = {{"tip_x", "mm", -reach, reach}, {"tip_y", "mm", -reach, reach}};
    reset(seed);
}

std::string Soft3dRig::description() const {
    return "Virtual soft arm: three pneumatic chambers 120 deg apart, each behind a PWM 3/2 "
           "valve, bend an elastomer arm (constant curvature, strain stiffening, chamber "
           "cross-coupling, elongation); an IR camera on the axis tracks the tip (perspective, "
           "marker noise, pixel quantization).";
}

void Soft3dRig::reset(std::uint64_t seed) {
    seed_ = seed;
    noise_.seed(rigphysics::mixSeed(seed));
    k_ = 0;
    vent();
}

void Soft3dRig::vent() {
    measured_.reset(); // a reading of the state before venting is not this state's
    x_.fill(0.0);
}

std::array<double, 2> Soft3dRig::cameraTip(const std::array<double, 7>& x) const {
    const Soft3dParameters& q = parameters_;
    const double meanPressure = (x[0] + x[1] + x[2]) / 3.0;
    const double length = q.length * (1.0 + q.elongation * meanPressure);
    const double bend = std::hypot(x[3], x[4]);
    // Constant curvature: radial offset L(1 − cos θ)/θ along β/θ, depth L sin θ/θ; both
    // written over θ² and θ so the straight arm (θ → 0) needs no special direction.
    const double radialPerBend = bend < 1e-4 ? length * (0.5 - bend * bend / 24.0)
                                             : length * (1.0 - std::cos(bend)) / (bend * bend);
    const double depth =
        bend < 1e-4 ? length * (1.0 - bend * bend / 6.0) : length * std::sin(bend) / bend;
    // Pinhole camera calibrated in the plane of the resting tip: nearer points look larger.
    const double magnification = (q.cameraDistance - q.length) / (q.cameraDistance - depth);
    return {radialPerBend * x[3] * magnification, radialPerBend * x[4] * magnification};
}

RigSample Soft3dRig::measure() {
    if (measured_)
        return *measured_;
    const Soft3dParameters& q = parameters_;
    RigSample sample;
    sample.t = static_cast<double>(k_) * q.samplePeriod;
    const auto tip = cameraTip(x_);
    sample.outputs.resize(2);
    for (int axis = 0; axis < 2; ++axis)
        sample.outputs(axis) =
            rigphysics::quantize(tip[axis] + rigphysics::gaussian(noise_, q.tipNoise), q.pixelSize);
    sample.pressures.resize(3);
    for (int c = 0; c < 3; ++c)
        sample.pressures(c) = rigphysics::quantize(
            x_[c] + rigphysics::gaussian(noise_, q.pressureNoise), q.pressureResolution);
    measured_ = sample;
    return sample;
}

RigSample Soft3dRig::step(const Vector& duties) {
    const Soft3dParameters& q = parameters_;
    // Named, not a structured binding: the rates lambda below uses the duties, and a lambda
    // may not capture a structured binding before C++20 (clang refuses it).
    const auto clampedDuties = rigvalidation::clampDuties(name(), duties, inputs_);
    const Vector& duty = clampedDuties.first;

    // Measure sample k from the state at t_k (or take what measure() read of it) ...
    RigSample sample = measure();
    measured_.reset();
    sample.duties = duty;
    sample.clamped = clampedDuties.second;

    // ... then let the duties act for one sample period.
    const rigphysics::Valve valve{q.supplyPressure, q.crackingDuty, q.fullScaleDuty, q.fillRate,
                                  q.ventRate};
    std::array<double, 3> ex{}, ey{};
    for (int c = 0; c < 3; ++c) {
        const double angle = (q.firstChamberAngle + 120.0 * c) * kRadPerDeg;
        ex[c] = std::cos(angle);
        ey[c] = std::sin(angle);
    }
    const auto rates = [&](const std::array<double, 7>& x) -> std::array<double, 7> {
        std::array<double, 7> r{};
        const double total = x[0] + x[1] + x[2];
        double mx = 0.0, my = 0.0;
        for (int c = 0; c < 3; ++c) {
            // The chamber on the outside of the bend is stretched: more volume to fill.
            const double stretch = std::max(0.0, -(x[3] * ex[c] + x[4] * ey[c]));
            r[c] = valve.pressureRate(x[c], duty(c), 1.0 + q.volumeGrowth * stretch);
            // A chamber lengthens its side, so it pushes the tip away from itself; its
            // neighbours' bulging walls take part of its moment.
            const double share = std::max(0.0, 1.0 - q.crossCoupling * (total - x[c]));
            mx -= q.pressureGain * x[c] * share * ex[c];
            my -= q.pressureGain * x[c] * share * ey[c];
        }
        const double restoring = q.stiffness + q.stiffening * (x[3] * x[3] + x[4] * x[4]);
        r[3] = x[5];
        r[4] = x[6];
        r[5] = mx - restoring * x[3] - q.damping * x[5];
        r[6] = my - restoring * x[4] - q.damping * x[6];
        return r;
    };
    const double h = q.samplePeriod / q.substeps;
    for (int s = 0; s < q.substeps; ++s) {
        x_ = rigphysics::rk4Step(x_, h, rates);
        for (int c = 0; c < 3; ++c)
            x_[c] = std::clamp(x_[c], 0.0, q.supplyPressure);
    }
    ++k_;
    return sample;
}

} // namespace koopman
