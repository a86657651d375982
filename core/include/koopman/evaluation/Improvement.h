#pragma once
/// @file Improvement.h
/// @brief Improvement over the SSM baseline, (NRMSE_SSM − NRMSE) / NRMSE_SSM (METHOD.md §7):
/// the one formula behind the sweep's tables, results.json and the GUI's Results table.
#include <optional>

namespace koopman {

struct FitOutcome;

/// @brief Improvement of a fit over the SSM, on the training (modeling) and test
/// (prediction) parts.
struct Improvement {
    std::optional<double> train;
    std::optional<double> test;
};

/// (ssm − nrmse) / ssm; null when either NRMSE is missing or `ssm` is not > 0 (a relative
/// gain over nothing has no meaning). A perfect fit (nrmse = 0) gains 1.
[[nodiscard]] std::optional<double> improvementOverSsm(const std::optional<double>& ssm,
                                                       const std::optional<double>& nrmse);

/// Both sets of `fit` against the same sets of `ssm`.
[[nodiscard]] Improvement improvementOverSsm(const FitOutcome& ssm, const FitOutcome& fit);

} // namespace koopman
