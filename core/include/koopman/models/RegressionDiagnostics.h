#pragma once
/// @file RegressionDiagnostics.h
/// @brief What the least squares of a Koopman fit learned about its own regressor matrix R
/// (METHOD.md §6): the rank the solver kept, the spread of the Gram's kept eigenvalues, and
/// which columns are constant or combinations of earlier ones. The raw material of a fit's
/// `health` record (evaluation/FitHealth.h, docs/health.md).
#include "koopman/Types.h"

#include <vector>

namespace koopman {

/// Columns named in `constantColumns` / `dependentColumns` at most (the counts are exact).
inline constexpr Index kDiagnosticsNamedColumns = 5;

/// @brief The numbers of one least-squares solve; filled by fitLeastSquares when asked.
struct RegressionDiagnostics {
    Index rows = 0;    ///< K, snapshot pairs
    Index columns = 0; ///< columns of R
    /// Eigenvalues of the Gram RᵀR (or of R Rᵀ in the K x K form: the same nonzero ones) at or
    /// above the solver's cutoff (kGramEigenvalueCutoff · λ_max): the rank of the fit.
    Index rank = 0;
    double largestEigenvalue = 0.0;
    double smallestKeptEigenvalue = 0.0;
    double ridge = 0.0; ///< λ of the solve (0: minimum norm)
    bool kernelForm = false;
    /// Columns that are combinations of the columns before them (in order, the first
    /// kDiagnosticsNamedColumns), found by the in-order scan of dependentColumns().
    std::vector<Index> dependentColumns;
    /// Columns (other than R's own constant, when it has one) whose value is the same on
    /// every row: their count and the first kDiagnosticsNamedColumns.
    Index constantCount = 0;
    std::vector<Index> constantColumns;

    /// columns − rank: how many columns the solver could not tell apart from the others.
    [[nodiscard]] Index collinearCount() const { return columns - rank; }
    /// λ_max / λ_min over the kept eigenvalues; 0 when nothing was kept.
    [[nodiscard]] double conditionNumber() const;
    /// (λ_max + λ) / (λ_min + λ) with λ_min the smallest eigenvalue of the Gram (0 when the
    /// rank is short): what a ridge solve actually faces. Equals conditionNumber() for λ = 0
    /// and full rank.
    [[nodiscard]] double regularizedConditionNumber() const;
};

/// The first `limit` columns j of the symmetric positive semi-definite `gram` (lower triangle
/// read) whose part not explained by the kept columns before them has a squared norm below
/// `cutoff` (an in-order, left-looking Cholesky that skips such columns). With the solver's
/// cutoff (kGramEigenvalueCutoff · λ_max) it names, in exact arithmetic, columns − rank
/// columns: for a duplicated column, the later copy.
[[nodiscard]] std::vector<Index> dependentColumns(const Matrix& gram, double cutoff, Index limit);

/// @brief The range of each column of R over the blocks seen so far: a column whose smallest
/// and largest values agree is constant.
class ColumnRanges {
public:
    explicit ColumnRanges(Index columns);
    void add(const Eigen::Ref<const Matrix>& block);
    /// Constant columns other than `except` (R's intercept; -1: none) into `diagnostics`.
    void report(Index except, RegressionDiagnostics& diagnostics) const;

private:
    RowVector lowest_;
    RowVector highest_;
};

} // namespace koopman
