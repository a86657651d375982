#pragma once
/// @file FrequencyResponse.h
/// @brief The frequency response G(e^{j2πf·Ts}) = C (e^{j2πf·Ts} I − A)⁻¹ B + D of a discrete
/// LTI system, and its log-spaced frequency grid (docs/analysis.md).
///
/// Computed as MATLAB's freqresp does (Laub's method): A = Q H Qᵀ once (Hessenberg), then one
/// O(N²) Hessenberg solve (zI − H) X = QᵀB per frequency, so a lifted state of a few hundred
/// costs milliseconds per point, and a defective A needs no eigenvectors.
#include "koopman/Types.h"
#include "koopman/prep/Scaling.h"

#include <complex>
#include <vector>

namespace koopman {

/// `n` frequencies from `lo` to `hi` (both > 0, lo <= hi), equally spaced in log f; n = 1
/// gives {lo}. Throws InputError ("frequency range: …") for a bad grid.
[[nodiscard]] std::vector<double> logFrequencyGrid(double lo, double hi, int n);

/// The default grid: 200 points from Nyquist / 1000 to Nyquist = 1 / (2 Ts).
[[nodiscard]] std::vector<double> defaultFrequencyGrid(double samplePeriod);

/// @brief G at each frequency: `gain[output][input][f]`, complex.
struct FrequencyResponse {
    std::vector<double> frequencies;
    std::vector<std::vector<std::vector<std::complex<double>>>> gain;
};

/// The response of (A, B, C, D) at `frequencies` (same unit as 1 / samplePeriod). At a
/// frequency where e^{j2πf·Ts} is an eigenvalue of A the gain is infinite (both parts).
[[nodiscard]] FrequencyResponse frequencyResponse(const Matrix& A, const Matrix& B, const Matrix& C,
                                                  const Matrix& D,
                                                  const std::vector<double>& frequencies,
                                                  double samplePeriod);

/// The response of a model fitted on scaled data (v' = (v − c) / h, METHOD.md §2) in the
/// session's units: gain[j][i] · h_{y,j} / h_{u,i} (the centres drop out of a small-signal
/// gain). Throws InputError when the scaling's channel counts do not match.
[[nodiscard]] FrequencyResponse inPhysicalUnits(FrequencyResponse scaled, const Scaling& scaling);

/// 20 log10 |g| and the phase in degrees in (−180, 180] (atan2, not unwrapped).
[[nodiscard]] double magnitudeDb(std::complex<double> g);
[[nodiscard]] double phaseDegrees(std::complex<double> g);
/// The phase along f made continuous (jumps of more than 180° folded), for plots.
[[nodiscard]] std::vector<double> unwrappedPhaseDegrees(const std::vector<std::complex<double>>& g);

} // namespace koopman
