#pragma once
/// @file RidgePathPlot.h
/// @brief The regularization path of a sweep with a λ grid: the validation NRMSE (Algorithm
/// 1's hold-out) against λ, one panel per Koopman model, one line per basis, each at the
/// degree the hold-out picked for that basis and model.
#include "koopman/evaluation/Sweep.h"

#include <optional>
#include <vector>

class QCustomPlot;

namespace kw {

/// @brief One point of a path: λ and its validation NRMSE (null when that fit diverged,
/// failed or was refused).
struct RidgePathPoint {
    double ridge = 0.0;
    std::optional<double> nrmse;
};

/// The path of (basis, model, delays) at its best degree, sorted by λ; empty when no degree
/// validated or the sweep has no λ grid.
[[nodiscard]] std::vector<RidgePathPoint> ridgePath(const koopman::SweepResult& result,
                                                    const std::string& basis,
                                                    const std::string& model, int delays);

/// Clears `plot` and fills it for one delay count. λ = 0 (the minimum-norm fit) sits one
/// decade left of the smallest positive λ, labelled "0", since a log axis has no zero.
void fillRidgePathPlot(QCustomPlot* plot, const koopman::SweepResult& result, int delays);

} // namespace kw
