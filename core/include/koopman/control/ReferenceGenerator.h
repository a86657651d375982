#pragma once
/// @file ReferenceGenerator.h
/// @brief Reference trajectories for closed-loop control made to fit a model: steps, a sine,
/// and for two outputs a circle or a figure-eight, placed inside the range its training data
/// covered (the saved scaling's centre ± half of each output), warned about and clipped where
/// the user's centre or amplitude would take them outside (docs/control.md).
#include "koopman/control/Reference.h"
#include "koopman/prep/Scaling.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace koopman {

enum class ReferenceShape { Steps, Sine, Circle, FigureEight };

/// "steps", "sine", "circle", "figure8"; throws InputError listing them for anything else.
[[nodiscard]] ReferenceShape referenceShapeFromString(const std::string& name);

/// @brief What to generate. Times in seconds; centres and amplitudes in the outputs' units.
struct ReferenceRequest {
    ReferenceShape shape = ReferenceShape::Steps;
    double ts = 0.1;        ///< the model's sample period: one row per sample
    double settle = 10.0;   ///< the first value is held this long (the arm starts at rest)
    double duration = 60.0; ///< length of the shape after the settle time
    double period = 20.0;   ///< sine, circle, figure-eight: one lap
    double hold = 12.0;     ///< steps: time on each level
    /// Default amplitude as a fraction of each output's training half-range. 0.5 keeps a
    /// circle inside the disc a three-chamber arm reaches although the range is a box.
    double fraction = 0.5;
    std::vector<double> center;    ///< per output; empty: the training range's centre
    std::vector<double> amplitude; ///< per output; empty: fraction × the half-range
    int planeX = 0, planeY = 1;    ///< circle / figure-eight: the two outputs (indices)
    std::uint64_t seed = 0;        ///< steps: which levels (a low-discrepancy sequence)
    bool clip = true;              ///< keep every value inside the training range
};

/// @brief The trajectory, and a line per output that left the training range.
struct GeneratedReference {
    Reference reference;
    std::vector<std::string> warnings;
};

/// Generates `request` for a model with `outputs` whose training data covered
/// `range[j].center ± range[j].half`. Throws InputError for a shape the outputs can not take
/// (a circle with one output), sizes that disagree with the outputs, or non-positive times.
[[nodiscard]] GeneratedReference generateReference(const ReferenceRequest& request,
                                                   const ChannelList& outputs,
                                                   const std::vector<ChannelScale>& range);

/// Writes REF.csv (CONTRACT.md: header `t,<output names>`, one row per sample at `ts`), ten
/// significant digits, the file readReferenceCsv reads. Throws InputError naming the file
/// when it can not be written.
void writeReferenceCsv(const std::filesystem::path& file, const Reference& reference,
                       const ChannelList& outputs, double ts);

} // namespace koopman
