#pragma once
/// @file N4sid.h
/// @brief N4SID subspace identification (Van Overschee & De Moor 1996) as METHOD.md §6 pins
/// it down, SLICOT's METH = 'N' route: s block rows, the data equations of all parts stacked
/// into one streamed LQ factor, the order from the SVD of the projection (IB01ND), A and C
/// from the regression on the estimated state sequences (IB01PD), then B, D and every part's
/// x0 by output-error least squares.
#include "koopman/Types.h"
#include "koopman/models/LtiSystem.h"
#include "koopman/models/Model.h" // CancelFlag

#include <vector>

namespace koopman {

/// @brief One stretch of deviation data (means already removed): no Hankel column and no
/// simulation crosses from one segment to the next.
struct IoSegment {
    Matrix u; ///< K x m
    Matrix y; ///< K x n
};

struct N4sidOptions {
    int blockRows = 10; ///< s
    int order = 0;      ///< n_x; 0 = by the largest log singular-value gap (orderFromGap)
};

struct N4sidResult {
    LtiSystem system;
    Vector singularValues;             ///< of the projection P (n4sidSubspace), descending
    std::vector<Vector> initialStates; ///< x0 of each segment from the B/D regression
};

/// The i ≤ 9 maximizing log σ_i − log σ_{i+1} over the first ten singular values (1-based;
/// values below ε·σ_1, rounding rather than signal, are floored at ε·σ_1 so that gaps inside
/// the noise floor of exact data are zero and the gap stays finite).
[[nodiscard]] int orderFromGap(const Vector& singularValues);

/// The largest order the state regression can give: X_{s+1} = Γ_up⁺ (…) needs Γ_up, (s − 1)·n
/// rows, to have at least n_x of them.
[[nodiscard]] int maximalOrder(int blockRows, int outputs);

/// @brief The full identification. Throws InputError when the data are too short for the
/// Hankel matrices or the order is out of range, NumericalError when an input channel carries
/// no excitation at all (identically zero after mean removal) or the projection is zero.
[[nodiscard]] N4sidResult identifyN4sid(const std::vector<IoSegment>& segments,
                                        const N4sidOptions& options, CancelFlag cancel = nullptr);

/// @brief The subspace step (SLICOT IB01ND, METH = 'N') on the LQ factor L of the stacked
/// block-Hankel data, rows in the order [U_f; U_p; Y_p; Y_f] (s block rows each; H = L Qᵀ):
/// the SVD of P = (Y_f Π⊥) projected onto the rows of W_p Π⊥, where W_p = [U_p; Y_p] and Π⊥
/// removes the row space of U_f. Its left singular vectors (s·n of them) span Γ.
struct N4sidSubspace {
    Matrix leftVectors;    ///< s·n x s·n, orthonormal columns
    Vector singularValues; ///< descending
};
[[nodiscard]] N4sidSubspace n4sidSubspace(const Matrix& L, int blockRows, Index inputs,
                                          Index outputs);

/// @brief A and C by the N4SID regression on the estimated state sequences (SLICOT IB01PD,
/// METH = 'N'): with Γ = the first n_x left singular vectors (orthonormal columns),
/// X_s = Γᵀ (Y_f projected on [U_f; W_p]), X_{s+1} = Γ_up⁺ (Y_{s+1|2s-1} projected on
/// [U_f; W_p; Y_{s|s}]), and [X_{s+1}; Y_{s|s}] = [A K1; C K2] [X_s; U_f] in least squares,
/// all computed on the rows of L. Truncated (1e-10) solves throughout.
void systemFromStateRegression(const Matrix& L, const Matrix& gamma, int blockRows, Index inputs,
                               Index outputs, Matrix& A, Matrix& C);

/// @brief B, D and each segment's x0 given A and C: y_k = C A^k x0 + Σ C A^{k-1-τ} B u_τ + D u_k
/// is linear in (vec B, vec D, x0 of every segment); the regression over all segments is
/// solved exactly as one least-squares problem, by block elimination of its block-angular
/// structure (each segment's x0 eliminated through a streamed Householder QR of its own rows),
/// with truncated (1e-10) SVDs for the min-norm parts.
void fitInputMatrices(const std::vector<IoSegment>& segments, const Matrix& A, const Matrix& C,
                      Matrix& B, Matrix& D, std::vector<Vector>& initialStates,
                      CancelFlag cancel = nullptr);

} // namespace koopman
