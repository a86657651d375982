#include "koopman/models/MinNormSolver.h"

#include "koopman/Error.h"
#include "koopman/models/Blas.h"
#include "koopman/models/FitProgress.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <string>

namespace koopman {

namespace {

void throwIfCancelled(CancelFlag cancel) {
    if (cancel && cancel->load())
        throw CancelledError("cancelled");
}

Matrix solveRidge(const Matrix& gram, const Matrix& cross, double ridge) {
    Matrix shifted = gram.selfadjointView<Eigen::Lower>();
    shifted.diagonal().array() += ridge;
    Matrix x = cross;
    if (blas::choleskySolve(Matrix(shifted), x))
        return x;
    // G + λI is positive definite in exact arithmetic; LDLT copes when rounding of a huge G
    // swamps a tiny λ.
    Eigen::LDLT<Matrix> ldlt(shifted);
    if (ldlt.info() != Eigen::Success)
        throw NumericalError("ridge normal equations (lambda = " + std::to_string(ridge) +
                             ") could not be factorized");
    return ldlt.solve(cross);
}

Matrix solveMinNorm(const Matrix& gram, const Matrix& cross) {
    // Λ⁺: eigenvalues below kGramEigenvalueCutoff · λ_max count as zero (METHOD.md §6).
    const auto pseudoInverse = [](const Vector& lambda) { // ascending
        const double lambdaMax = lambda.size() > 0 ? lambda(lambda.size() - 1) : 0.0;
        Vector inverse = Vector::Zero(lambda.size());
        if (lambdaMax > 0.0) {
            const double cutoff = kGramEigenvalueCutoff * lambdaMax;
            for (Index i = 0; i < lambda.size(); ++i)
                if (lambda(i) >= cutoff)
                    inverse(i) = 1.0 / lambda(i);
        }
        return inverse;
    };
    // V Λ⁺ Vᵀ C without forming G⁺.
    Matrix x;
    if (!blas::symmetricSpectralSolve(gram, cross, pseudoInverse, x))
        throw NumericalError("eigen-decomposition of the " + std::to_string(gram.rows()) + " x " +
                             std::to_string(gram.cols()) + " Gram matrix failed");
    return x;
}

Matrix fitGramForm(const RegressionProblem& problem, const LeastSquaresOptions& options) {
    GramAccumulator acc(problem.regressorDim(), problem.targetDim(), options.update);
    Matrix r;
    Matrix t;
    for (Index first = 0; first < problem.rows(); first += options.blockRows) {
        throwIfCancelled(options.cancel);
        const Index count = std::min(options.blockRows, problem.rows() - first);
        problem.regressorBlock(first, count, r);
        problem.targetBlock(first, count, t);
        acc.add(r, t);
        reportFitProgress(double(first + count), double(problem.rows()));
    }
    throwIfCancelled(options.cancel);
    const FitProgressStage solving("solving"); // one LAPACK call: no progress inside it
    return solveGram(acc.gram(), acc.cross(), options.ridge).transpose();
}

// W = Tᵀ (R Rᵀ + λI)⁺ R: the same minimum-norm (or ridge) solution, through K x K matrices only.
Matrix fitKernelForm(const RegressionProblem& problem, const LeastSquaresOptions& options) {
    const Index k = problem.rows();
    const Index block = options.blockRows;
    Matrix kernel = Matrix::Zero(k, k); // lower triangle of R Rᵀ
    Matrix ri;
    Matrix rj;
    for (Index i0 = 0; i0 < k; i0 += block) {
        const Index ni = std::min(block, k - i0);
        problem.regressorBlock(i0, ni, ri);
        for (Index j0 = 0; j0 < i0; j0 += block) {
            throwIfCancelled(options.cancel);
            const Index nj = std::min(block, k - j0);
            problem.regressorBlock(j0, nj, rj); // recomputed: R is never stored whole
            blas::gemm(blas::Op::None, ri, blas::Op::Transpose, rj, kernel.block(i0, j0, ni, nj));
        }
        throwIfCancelled(options.cancel);
        blas::syrkLower(blas::Op::None, ri, kernel.block(i0, i0, ni, ni), 0.0);
        // Block row i of the lower triangle costs in proportion to i + 1 blocks.
        const double blocksDone = double(i0 + ni) / double(block);
        const double blocksAll = double(k) / double(block);
        reportFitProgress(blocksDone * (blocksDone + 1.0), blocksAll * (blocksAll + 1.0));
    }

    // X = (R Rᵀ)⁺ T. T is gathered whole: it is K x targetDim, the size of X anyway.
    Matrix t;
    Matrix targets(k, problem.targetDim());
    for (Index i0 = 0; i0 < k; i0 += block) {
        const Index ni = std::min(block, k - i0);
        problem.targetBlock(i0, ni, t);
        targets.middleRows(i0, ni) = t;
    }
    throwIfCancelled(options.cancel);
    const Matrix x = [&] {
        const FitProgressStage solving("solving"); // one LAPACK call: no progress inside it
        return solveGram(kernel, targets, options.ridge);
    }();

    Matrix w = Matrix::Zero(problem.targetDim(), problem.regressorDim());
    for (Index i0 = 0; i0 < k; i0 += block) {
        throwIfCancelled(options.cancel);
        const Index ni = std::min(block, k - i0);
        problem.regressorBlock(i0, ni, ri);
        blas::gemm(blas::Op::Transpose, x.middleRows(i0, ni), blas::Op::None, ri, w, 1.0, 1.0);
    }
    return w;
}

} // namespace

Matrix solveGram(const Matrix& gram, const Matrix& cross, double ridge) {
    if (gram.rows() != gram.cols() || gram.rows() != cross.rows())
        throw NumericalError("solveGram: a " + std::to_string(gram.rows()) + " x " +
                             std::to_string(gram.cols()) + " Gram does not match a " +
                             std::to_string(cross.rows()) + "-row right-hand side");
    if (!(ridge >= 0.0))
        throw InputError("ridge (λ): must be >= 0, got " + std::to_string(ridge));
    if (!gram.allFinite() || !cross.allFinite())
        throw NumericalError("the normal equations hold a non-finite value (the lifted data "
                             "overflow: lower the degree or check the data)");
    return ridge > 0.0 ? solveRidge(gram, cross, ridge) : solveMinNorm(gram, cross);
}

LeastSquaresForm resolvedForm(LeastSquaresForm form, Index regressorDim, Index rows) {
    if (form != LeastSquaresForm::Automatic)
        return form;
    return regressorDim <= rows ? LeastSquaresForm::Gram : LeastSquaresForm::Kernel;
}

Matrix fitLeastSquares(const RegressionProblem& problem, const LeastSquaresOptions& options) {
    if (problem.rows() <= 0)
        throw InputError("no snapshot pairs to fit: every training part needs at least "
                         "d + 2 samples");
    if (options.blockRows <= 0)
        throw InputError("least squares: block size must be positive");
    const auto form = resolvedForm(options.form, problem.regressorDim(), problem.rows());
    return form == LeastSquaresForm::Gram ? fitGramForm(problem, options)
                                          : fitKernelForm(problem, options);
}

} // namespace koopman
