#include "koopman/models/GramAccumulator.h"

#include "koopman/Error.h"
#include "koopman/models/Blas.h"

#include <string>

namespace koopman {

GramAccumulator::GramAccumulator(Index regressorDim, Index targetDim, GramUpdate update)
    : update_(update), gram_(Matrix::Zero(regressorDim, regressorDim)),
      cross_(Matrix::Zero(regressorDim, targetDim)) {}

void GramAccumulator::add(const Eigen::Ref<const Matrix>& regressor,
                          const Eigen::Ref<const Matrix>& target) {
    if (regressor.cols() != gram_.rows() || target.cols() != cross_.cols() ||
        regressor.rows() != target.rows())
        throw NumericalError("GramAccumulator: block of " + std::to_string(regressor.rows()) +
                             " x " + std::to_string(regressor.cols()) + " regressor and " +
                             std::to_string(target.rows()) + " x " + std::to_string(target.cols()) +
                             " target does not fit");
    using blas::Op;
    if (update_ == GramUpdate::RankUpdate)
        blas::syrkLower(Op::Transpose, regressor, gram_, 1.0);
    else
        blas::gemm(Op::Transpose, regressor, Op::None, regressor, gram_, 1.0, 1.0);
    blas::gemm(Op::Transpose, regressor, Op::None, target, cross_, 1.0, 1.0);
    rows_ += regressor.rows();
}

Matrix GramAccumulator::gram() const {
    if (update_ == GramUpdate::Gemm)
        return gram_;
    Matrix full = gram_.selfadjointView<Eigen::Lower>();
    return full;
}

} // namespace koopman
