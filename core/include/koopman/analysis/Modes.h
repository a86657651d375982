#pragma once
/// @file Modes.h
/// @brief Eigenvalues of a state matrix and the continuous-time reading of each one
/// (docs/analysis.md): s = log(λ) / Ts on the principal branch, as MATLAB's `damp` does.
#include "koopman/Types.h"

#include <complex>
#include <optional>
#include <vector>

namespace koopman {

/// Eigenvalues of the square real matrix `a` (Eigen's real Schur route), by decreasing
/// modulus; equal moduli by decreasing imaginary part, then decreasing real part, so a
/// conjugate pair lists +im first. Throws NumericalError when the iteration does not converge.
[[nodiscard]] std::vector<std::complex<double>> eigenvaluesByModulus(const Matrix& a);

/// @brief One mode. With a sample time the frequencies are in Hz and the time constant in
/// s; without one (`samplePeriod` 1 per sample) in cycles/sample and samples.
struct Mode {
    std::complex<double> lambda;
    double magnitude = 0.0;                 ///< |λ|
    std::optional<double> naturalFrequency; ///< |s| / 2π; null for λ = 0 (s = −∞)
    std::optional<double> frequency;        ///< |Im s| / 2π, the oscillation (damped) frequency
    std::optional<double> dampingRatio; ///< −Re s / |s|; null for λ = 1 (s = 0); 1 for λ = 0
    std::optional<double> timeConstant; ///< −1 / Re s (negative: growing); null for |λ| = 1
};

/// The mode of `lambda` for sample time `samplePeriod` (> 0).
[[nodiscard]] Mode modeOf(std::complex<double> lambda, double samplePeriod);

/// max |λ| (0 for an empty list).
[[nodiscard]] double spectralRadius(const std::vector<std::complex<double>>& eigenvalues);

/// How many eigenvalues lie outside the unit circle: |λ| > 1 + tolerance.
[[nodiscard]] int modesOutsideUnitCircle(const std::vector<std::complex<double>>& eigenvalues,
                                         double tolerance = 1e-9);

} // namespace koopman
