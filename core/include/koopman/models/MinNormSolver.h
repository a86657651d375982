#pragma once
/// @file MinNormSolver.h
/// @brief The least squares of METHOD.md §6: the minimum-norm solution through a truncated
/// eigen-decomposition of a Gram matrix, or ridge normal equations by Cholesky; streamed over
/// a RegressionProblem in the N x N form (N ≤ K) or the K x K form (N > K).
#include "koopman/Types.h"
#include "koopman/models/GramAccumulator.h"
#include "koopman/models/Model.h"
#include "koopman/models/RegressionDiagnostics.h"
#include "koopman/models/RegressionProblem.h"

namespace koopman {

/// Eigenvalues of a Gram below this fraction of the largest are discarded: the singular values
/// of R below 1e-7 σ_max (METHOD.md §6).
inline constexpr double kGramEigenvalueCutoff = 1e-14;

/// X = G⁺ C with G⁺ the pseudo-inverse of the symmetric positive semi-definite `gram` whose
/// eigenvalues below kGramEigenvalueCutoff · λ_max count as zero (only the lower triangle is
/// read). With `ridge` > 0: X = (G + ridge·I)⁻¹ C by Cholesky. Throws NumericalError when the
/// eigensolver or the factorization fails. With `diagnostics`, records the rank and the kept
/// eigenvalues (for a ridge solve from an extra eigenvalues-only decomposition).
[[nodiscard]] Matrix solveGram(const Matrix& gram, const Matrix& cross, double ridge,
                               RegressionDiagnostics* diagnostics = nullptr);
struct SharedGram;
/// The same, for a Gram several fits share: a ridge solve's eigenvalues for the record are
/// computed once for all of them (`shared` holds them; null: as above).
[[nodiscard]] Matrix solveGram(const Matrix& gram, const Matrix& cross, double ridge,
                               RegressionDiagnostics* diagnostics, const SharedGram* shared);

/// Which normal equations a streamed fit forms.
enum class LeastSquaresForm {
    Automatic, ///< Gram when regressorDim ≤ rows, else Kernel
    Gram,      ///< RᵀR (regressorDim²) and RᵀT
    Kernel     ///< R Rᵀ (rows²), then W = Tᵀ (R Rᵀ)⁺ R
};

struct LeastSquaresOptions {
    double ridge = 0.0;             ///< λ ≥ 0
    Index blockRows = 512;          ///< rows of R built at a time
    LeastSquaresForm form = LeastSquaresForm::Automatic;
    GramUpdate update = GramUpdate::RankUpdate;
    CancelFlag cancel = nullptr;    ///< checked between blocks: throws CancelledError
    /// When set, filled with what the solve learned about R (rank, eigenvalue spread,
    /// constant and dependent columns); costs an extra scan only when R is rank-deficient or
    /// near-singular (docs/health.md).
    RegressionDiagnostics* diagnostics = nullptr;
    /// R's own constant column (the lifted state's 1), not reported as a constant column.
    Index interceptColumn = -1;
};

/// Above this many columns the in-order scan that names dependent columns is skipped (its
/// cost grows as columns · rank²); the counts stay exact.
inline constexpr Index kDependentScanMaxColumns = 3000;
/// A fit is near-singular when its Gram's condition number exceeds this (docs/health.md).
inline constexpr double kNearSingularCondition = 1e12;

/// W (targetDim x regressorDim) minimizing Σ_k ‖t_k − W r_k‖² + λ‖W‖²_F, the minimum-norm one
/// when λ = 0. Both forms give the same W (up to rounding); the K x K form never holds a
/// regressorDim² matrix. Throws InputError when the problem has no rows.
[[nodiscard]] Matrix fitLeastSquares(const RegressionProblem& problem,
                                     const LeastSquaresOptions& options = {});

/// The form fitLeastSquares uses for these options and this problem.
[[nodiscard]] LeastSquaresForm resolvedForm(LeastSquaresForm form, Index regressorDim, Index rows);

} // namespace koopman
