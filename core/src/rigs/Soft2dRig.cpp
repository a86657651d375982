#include "koopman/rigs/Soft2dRig.h"

#include "RigPhysics.h"
#include "RigValidation.h"

#include <cmath>

namespace koopman {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

rigphysics::Valve valveOf(const Soft2dParameters& p) {
    return {p.supplyPressure, p.crackingDuty, p.fullScaleDuty, p.fillRate, p.ventRate};
}

void validate(const Soft2dParameters& p) {
    using rigvalidation::requireNonNegative;
    using rigvalidation::requirePositive;
    const char* rig = "soft2d";
    requirePositive(rig, "samplePeriod", p.samplePeriod);
    requirePositive(rig, "substeps", p.substeps);
    rigvalidation::requireRange(rig, "dutyMin", p.dutyMin, "dutyMax", p.dutyMax);
    rigvalidation::requireRange(rig, "crackingDuty", p.crackingDuty, "fullScaleDuty",
                                p.fullScaleDuty);
    requirePositive(rig, "supplyPressure", p.supplyPressure);
    requirePositive(rig, "fillRate", p.fillRate);
    requirePositive(rig, "ventRate", p.ventRate);
    requireNonNegative(rig, "volumeGrowth", p.volumeGrowth);
    requireNonNegative(rig, "pressureGain", p.pressureGain);
    requirePositive(rig, "stiffness", p.stiffness);
    requireNonNegative(rig, "stiffening", p.stiffening);
    requirePositive(rig, "damping", p.damping);
    requireNonNegative(rig, "creepStiffness", p.creepStiffness);
    requirePositive(rig, "creepTime", p.creepTime);
    requireNonNegative(rig, "angleNoise", p.angleNoise);
    requireNonNegative(rig, "angleResolution", p.angleResolution);
    requireNonNegative(rig, "angleBacklash", p.angleBacklash);
    requireNonNegative(rig, "pressureNoise", p.pressureNoise);
    requireNonNegative(rig, "pressureResolution", p.pressureResolution);
}

} // namespace

Soft2dParameters Soft2dParameters::withoutNoise() const {
    Soft2dParameters p = *this;
    p.angleNoise = p.angleResolution = p.angleBacklash = 0.0;
    p.pressureNoise = p.pressureResolution = 0.0;
    return p;
}

nlohmann::json Soft2dParameters::toJson() const {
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
            {"pressure_gain", pressureGain},
            {"stiffness", stiffness},
            {"stiffening", stiffening},
            {"damping", damping},
            {"creep_stiffness", creepStiffness},
            {"creep_time", creepTime},
            {"angle_noise", angleNoise},
            {"angle_resolution", angleResolution},
            {"angle_backlash", angleBacklash},
            {"pressure_noise", pressureNoise},
            {"pressure_resolution", pressureResolution}};
}

Soft2dRig::Soft2dRig(const Soft2dParameters& parameters, std::uint64_t seed)
    : parameters_(parameters) {
    validate(parameters_);
    inputs_ = {{"duty", "counts", parameters_.dutyMin, parameters_.dutyMax}};
    pressures_ = {{"chamber", "kPa", 0.0, parameters_.supplyPressure}};
    outputs_ = {{"angle", "deg", -10.0, 150.0}};
    reset(seed);
}

std::string Soft2dRig::description() const {
    return "Virtual soft finger: one pneumatic chamber behind a PWM 3/2 valve bends an "
           "elastomer finger (strain stiffening, viscoelastic creep); a flex sensor reads "
           "the bending angle (noise, backlash, ADC quantization).";
}

void Soft2dRig::reset(std::uint64_t seed) {
    seed_ = seed;
    noise_.seed(rigphysics::mixSeed(seed));
    k_ = 0;
    vent();
}

void Soft2dRig::vent() {
    measured_.reset(); // a reading of the state before venting is not this state's
    x_ = {0.0, 0.0, 0.0, 0.0};
    sensorStrip_ = 0.0;
}

RigSample Soft2dRig::measure() {
    if (measured_)
        return *measured_;
    const Soft2dParameters& q = parameters_;
    RigSample sample;
    sample.t = static_cast<double>(k_) * q.samplePeriod;
    // Sample k reads the state at t_k.
    const double angle = x_[1] * kDegPerRad;
    if (angle > sensorStrip_ + q.angleBacklash / 2)
        sensorStrip_ = angle - q.angleBacklash / 2;
    else if (angle < sensorStrip_ - q.angleBacklash / 2)
        sensorStrip_ = angle + q.angleBacklash / 2;
    const double angleRead = sensorStrip_ + rigphysics::gaussian(noise_, q.angleNoise);
    const double pressureRead = x_[0] + rigphysics::gaussian(noise_, q.pressureNoise);
    sample.outputs = Vector::Constant(1, rigphysics::quantize(angleRead, q.angleResolution));
    sample.pressures =
        Vector::Constant(1, rigphysics::quantize(pressureRead, q.pressureResolution));
    measured_ = sample;
    return sample;
}

RigSample Soft2dRig::step(const Vector& duties) {
    const Soft2dParameters& q = parameters_;
    const auto [duty, clamped] = rigvalidation::clampDuties(name(), duties, inputs_);

    // Measure first (or take what measure() read of this sample) ...
    RigSample sample = measure();
    measured_.reset();
    sample.duties = duty;
    sample.clamped = clamped;

    // ... then let the duty act for one sample period.
    const rigphysics::Valve valve = valveOf(q);
    const double u = duty(0);
    const auto rates = [&](const std::array<double, 4>& x) -> std::array<double, 4> {
        const double p = x[0], theta = x[1], rate = x[2], creep = x[3];
        const double volume = 1.0 + q.volumeGrowth * std::max(theta, 0.0);
        return {valve.pressureRate(p, u, volume), rate,
                q.pressureGain * p - q.stiffness * theta - q.stiffening * theta * theta * theta -
                    q.damping * rate - q.creepStiffness * (theta - creep),
                (theta - creep) / q.creepTime};
    };
    const double h = q.samplePeriod / q.substeps;
    for (int s = 0; s < q.substeps; ++s) {
        x_ = rigphysics::rk4Step(x_, h, rates);
        x_[0] = std::clamp(x_[0], 0.0, q.supplyPressure); // a chamber holds no vacuum
    }
    ++k_;
    return sample;
}

} // namespace koopman
