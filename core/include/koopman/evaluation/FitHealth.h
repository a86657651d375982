#pragma once
/// @file FitHealth.h
/// @brief The numerical health of one fit (docs/health.md): how well-posed its least squares
/// was, whether the fitted model is stable, how far the test data leave the training range,
/// and warnings in words for what makes an `ok` fit meaningless. Computed by runFit for every
/// fit that produced a model; carried by the `fit` JSON, sweep results, reports and the GUI.
#include "koopman/Types.h"
#include "koopman/data/Part.h"
#include "koopman/data/Session.h"
#include "koopman/evaluation/Score.h"
#include "koopman/models/Model.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace koopman {

/// Modes with |λ| above 1 + this count as outside the unit circle (rounding of a mode on it).
inline constexpr double kUnitCircleTolerance = 1e-9;
/// State matrices larger than this are not eigen-decomposed for the spectral radius (a dense
/// nonsymmetric eigenvalue problem costs about 10 N³).
inline constexpr Index kStabilityMaxDimension = 1500;
/// A test channel is reported outside the training range when more than this fraction of its
/// samples leave [-1, 1], or any sample leaves [-kFarOutsideRange, kFarOutsideRange].
inline constexpr double kOutsideRangeFraction = 0.01;
inline constexpr double kFarOutsideRange = 1.5;

/// @brief The least squares of a Koopman fit, with its columns named.
struct RegressionHealth {
    Index pairs = 0;                            ///< snapshot pairs fitted (rows of R)
    Index columns = 0;                          ///< regressors (columns of R)
    Index rank = 0;                             ///< eigenvalues the solver kept
    std::optional<double> conditionNumber;      ///< λ_max / λ_min of the kept eigenvalues
    std::optional<double> ridgeConditionNumber; ///< (λ_max + λ) / (λ_min + λ), ridge fits only
    std::string form;                           ///< "gram" or "kernel"
    Index collinearCount = 0;                   ///< columns − rank
    std::vector<std::string> collinearFirst;    ///< the first dependent columns, by name
    Index constantCount = 0;
    std::vector<std::string> constantFirst;
};

/// @brief The spectral radius of the fitted state matrix (which one: `matrix`).
struct StabilityHealth {
    std::string matrix;                   ///< what was decomposed, in words
    std::optional<double> spectralRadius; ///< null when not computed (`note` says why)
    Index modesOutside = 0;               ///< eigenvalues with |λ| > 1 + kUnitCircleTolerance
    std::string note;
};

/// @brief One test channel against the training range [-1, 1] (scaled units).
struct ChannelRangeHealth {
    std::string channel;
    std::string role; ///< "output" or "input"
    double fractionOutside = 0.0;
    double maxAbsScaled = 0.0;
    Index samples = 0;
};

/// @brief The `health` object of a fit.
struct FitHealth {
    std::optional<RegressionHealth> regression; ///< null for the SSM
    std::optional<StabilityHealth> stability;
    std::vector<ChannelRangeHealth> testRange;
    std::vector<std::string> warnings;

    [[nodiscard]] nlohmann::json toJson() const;
    /// Reads what toJson wrote (saved sweep results); throws InputError naming the field.
    [[nodiscard]] static FitHealth fromJson(const nlohmann::json& j);
};

/// Spectral radius and modes outside the unit circle of a square matrix (eigenvalues only).
[[nodiscard]] StabilityHealth stabilityOf(const Matrix& a, const std::string& matrix);

/// The stability record of a fitted model: KLM and KBM their A at u = 0 without the lifted
/// constant's mode (exactly 1 by construction); SSM its A; KNM the Jacobian of its state map
/// ζ_k ↦ ζ_{k+1} at ζ = 0, u = 0 (the centre of the training range). Null for other models.
[[nodiscard]] std::optional<StabilityHealth> modelStability(const Model& model);

/// The name of regressor column `column` of a Koopman model (KLM [z; u], KBM
/// [z; u_i z̄; u], KNM ψ([ζ; u])): "angle[k-1]" for a variable, "1" for the constant,
/// "duty[k]" for an input, "duty[k]·…" for a bilinear product, "column j" for a basis term.
[[nodiscard]] std::string regressorColumnName(const ModelConfig& config, Index liftedDim,
                                              Index column, const Session& session);

/// Each output and input channel of the scaled test parts against [-1, 1].
[[nodiscard]] std::vector<ChannelRangeHealth> testRangeHealth(const std::vector<Part>& scaledTest,
                                                              const Session& session);

/// The whole record of a fitted model, with its warnings: `train` and `test` are the fit's
/// free-run scores.
[[nodiscard]] FitHealth assessFitHealth(const Model& model, const Session& session,
                                        const std::vector<Part>& scaledTest,
                                        const PartSetScore& train, const PartSetScore& test);

} // namespace koopman
