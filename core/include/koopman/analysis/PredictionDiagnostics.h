#pragma once
/// @file PredictionDiagnostics.h
/// @brief What a session says about a fitted model beyond its free-run score
/// (docs/analysis.md): the h-step NRMSE for h = 1 … H, and the correlations of its one-step
/// residuals with themselves and with each input, with the 99 % band of MATLAB's `resid`.
#include "koopman/Types.h"
#include "koopman/data/Part.h"
#include "koopman/evaluation/Score.h"
#include "koopman/models/Model.h"

#include <optional>
#include <string>
#include <vector>

namespace koopman {

/// @brief NRMSE over the horizon: entry h − 1 is scoreAhead(model, parts, h) (METHOD.md §7).
struct HorizonCurve {
    std::vector<int> horizons;                                 ///< 1 … H
    std::vector<FitStatus> status;                             ///< per horizon
    std::vector<std::optional<double>> nrmse;                  ///< combined; null if diverged
    std::vector<std::vector<std::optional<double>>> perOutput; ///< [h][output]
};

/// The curve for h = 1 … maxHorizon (>= 1) on scaled parts. Stops early (throwing
/// CancelledError) when `cancel` is raised between horizons.
[[nodiscard]] HorizonCurve horizonCurve(const Model& model, const std::vector<Part>& scaledParts,
                                        int maxHorizon, CancelFlag cancel = nullptr);

/// @brief Residual correlations of the one-step predictions e_k = y_k − ŷ_{k|k−1} (scaled
/// units; a correlation is unit-free): per part the rows the one-step NRMSE scores
/// (k = d + 1 … K − 1), pooled over the parts, means removed, never across a part's ends.
struct ResidualCorrelations {
    Index samples = 0; ///< N, residual samples pooled
    int maxLag = 25;
    double band = 0.0; ///< 2.58 / sqrt(N): the 99 % band of a white residual
    std::vector<std::vector<double>> autocorrelation;               ///< [output][lag 0 … L]
    std::vector<std::vector<std::vector<double>>> crossCorrelation; ///< [output][input][lag]
    int skippedParts = 0; ///< parts whose one-step prediction diverged (not pooled)

    /// Lags l >= 1 of output j's autocorrelation (and every lag of its cross-correlations)
    /// outside ±band.
    [[nodiscard]] int autocorrelationOutside(std::size_t output) const;
    [[nodiscard]] int crossCorrelationOutside(std::size_t output, std::size_t input) const;
};

/// r_ee(l) = Σ ẽ_k ẽ_{k−l} / Σ ẽ_k², r_eu(l) = Σ ẽ_k ũ_{k−l} / sqrt(Σ ẽ² Σ ũ²) (ũ the input on
/// the same rows, l >= 0: the input l samples before the residual). Throws InputError when
/// no part has a residual sample or maxLag < 0.
[[nodiscard]] ResidualCorrelations
residualCorrelations(const Model& model, const std::vector<Part>& scaledParts, int maxLag = 25);

} // namespace koopman
