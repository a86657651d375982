#pragma once
/// @file Traces.h
/// @brief Measured against simulated outputs of a fitted model, in original units, over the
/// training or test parts laid end to end: what the GUI's Plots panel and the report's trace
/// figures (the paper's Figs. 3, 5, 6) draw. Plain C++, no Qt: the drawing code converts.
#include "koopman/data/Part.h"
#include "koopman/data/Session.h"
#include "koopman/models/Model.h"
#include "koopman/prep/Scaling.h"

#include <cstddef>
#include <optional>
#include <vector>

namespace koopman {

/// @brief Traces of one model over a set of parts.
///
/// Parts are concatenated on the time axis in session order, the first starting at 0, each
/// shifted to start one sample period after the previous one ends. Between two parts sits one
/// separator row, half a period after the previous part's end (the time axis stays sorted),
/// whose values are all NaN so that no line is drawn across a cut. `predicted` is NaN where
/// the model does not predict: the first d samples of each part, after a divergence, and
/// wherever the free run is not finite.
struct OutputTraces {
    std::vector<double> time;                   ///< s, on the concatenated axis
    std::vector<std::vector<double>> measured;  ///< per output, original units
    std::vector<std::vector<double>> predicted; ///< per output, original units
    std::vector<std::size_t> separators;        ///< rows of the NaN separators
    bool diverged = false;                      ///< the free run of some part diverged
    /// Row (of `time`) where the first diverged part stopped predicting: the diverged sample,
    /// or the part's last sample when that lies past its end.
    std::optional<std::size_t> divergedAt;
    std::optional<double> divergedAtTime; ///< time[*divergedAt]
};

/// Free run of `model` (fitted on data scaled by `scaling`) on every part with samples, laid
/// end to end as documented at OutputTraces. `samplePeriod` ≤ 0 counts as 1 s.
[[nodiscard]] OutputTraces simulateTraces(const Model& model, const Scaling& scaling,
                                          const std::vector<Part>& parts, double samplePeriod);

/// The same on the parts of `role` in `session`. Throws InputError naming the session when it
/// has no part of that role.
[[nodiscard]] OutputTraces simulateTraces(const Model& model, const Scaling& scaling,
                                          const Session& session, PartRole role);

} // namespace koopman
