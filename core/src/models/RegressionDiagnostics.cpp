#include "koopman/models/RegressionDiagnostics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace koopman {

double RegressionDiagnostics::conditionNumber() const {
    if (rank == 0 || !(smallestKeptEigenvalue > 0.0))
        return 0.0;
    return largestEigenvalue / smallestKeptEigenvalue;
}

double RegressionDiagnostics::regularizedConditionNumber() const {
    const double smallest = rank < columns ? 0.0 : smallestKeptEigenvalue;
    if (!(smallest + ridge > 0.0))
        return std::numeric_limits<double>::infinity();
    return (largestEigenvalue + ridge) / (smallest + ridge);
}

std::vector<Index> dependentColumns(const Matrix& gram, double cutoff, Index limit) {
    // Left-looking Cholesky over the columns in order: l_j = L_S⁻¹ G_{S,j} on the kept set S,
    // residual G_jj − ‖l_j‖²; a column whose residual falls below the cutoff is skipped. L is
    // packed by rows (row i of the i-th kept column at i(i+1)/2): rank²/2 numbers.
    const Index n = gram.rows();
    std::vector<Index> dependent;
    std::vector<Index> kept;
    std::vector<double> packed;
    Vector w(n);
    for (Index j = 0; j < n && static_cast<Index>(dependent.size()) < limit; ++j) {
        const Index s = static_cast<Index>(kept.size());
        for (Index i = 0; i < s; ++i) {
            const double* row = packed.data() + i * (i + 1) / 2;
            double v = gram(std::max(j, kept[i]), std::min(j, kept[i]));
            for (Index t = 0; t < i; ++t)
                v -= row[t] * w(t);
            w(i) = v / row[i];
        }
        const double residual = gram(j, j) - w.head(s).squaredNorm();
        if (!(residual > cutoff)) {
            dependent.push_back(j);
            continue;
        }
        packed.insert(packed.end(), w.data(), w.data() + s);
        packed.push_back(std::sqrt(residual));
        kept.push_back(j);
    }
    return dependent;
}

ColumnRanges::ColumnRanges(Index columns)
    : lowest_(RowVector::Constant(columns, std::numeric_limits<double>::infinity())),
      highest_(RowVector::Constant(columns, -std::numeric_limits<double>::infinity())) {}

void ColumnRanges::add(const Eigen::Ref<const Matrix>& block) {
    if (block.rows() == 0)
        return;
    lowest_ = lowest_.cwiseMin(block.colwise().minCoeff());
    highest_ = highest_.cwiseMax(block.colwise().maxCoeff());
}

void ColumnRanges::report(Index except, RegressionDiagnostics& diagnostics) const {
    diagnostics.constantCount = 0;
    diagnostics.constantColumns.clear();
    for (Index j = 0; j < lowest_.size(); ++j) {
        if (j == except || !(lowest_(j) == highest_(j)))
            continue;
        ++diagnostics.constantCount;
        if (static_cast<Index>(diagnostics.constantColumns.size()) < kDiagnosticsNamedColumns)
            diagnostics.constantColumns.push_back(j);
    }
}

} // namespace koopman
