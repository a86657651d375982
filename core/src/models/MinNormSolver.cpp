#include "koopman/models/MinNormSolver.h"

#include "koopman/Error.h"
#include "koopman/models/Blas.h"
#include "koopman/models/FitProgress.h"
#include "koopman/models/GramShare.h"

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

/// The rank and the kept eigenvalues' spread of the ascending eigenvalues `lambda` of a Gram,
/// at the solver's cutoff.
void recordSpectrum(const Vector& lambda, RegressionDiagnostics& diagnostics) {
    diagnostics.columns = diagnostics.columns > 0 ? diagnostics.columns : lambda.size();
    diagnostics.rank = 0;
    diagnostics.largestEigenvalue = lambda.size() > 0 ? lambda(lambda.size() - 1) : 0.0;
    diagnostics.smallestKeptEigenvalue = 0.0;
    if (!(diagnostics.largestEigenvalue > 0.0))
        return;
    const double cutoff = kGramEigenvalueCutoff * diagnostics.largestEigenvalue;
    for (Index i = 0; i < lambda.size(); ++i)
        if (lambda(i) >= cutoff) {
            if (diagnostics.rank == 0)
                diagnostics.smallestKeptEigenvalue = lambda(i);
            ++diagnostics.rank;
        }
}

/// A ridge solve never decomposes the Gram; its eigenvalues alone (no vectors) for the record,
/// computed once for the fits sharing `shared` (then of one Gram, whatever their λ).
void recordRidgeSpectrum(const Matrix& gram, RegressionDiagnostics& diagnostics,
                         const SharedGram* shared) {
    const auto compute = [&gram] {
        Vector lambda;
        return blas::symmetricEigenvalues(Matrix(gram), lambda) ? lambda : Vector();
    };
    const Vector lambda = shared ? shared->eigenvalues(compute) : compute();
    if (lambda.size() == gram.rows())
        recordSpectrum(lambda, diagnostics);
}

Matrix solveMinNorm(const Matrix& gram, const Matrix& cross, RegressionDiagnostics* diagnostics) {
    // Λ⁺: eigenvalues below kGramEigenvalueCutoff · λ_max count as zero (METHOD.md §6).
    const auto pseudoInverse = [diagnostics](const Vector& lambda) { // ascending
        if (diagnostics)
            recordSpectrum(lambda, *diagnostics);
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

/// Whether the solve found something to name: columns it dropped or a spread of eigenvalues
/// that makes the fit near-singular.
bool needsDependentScan(const RegressionDiagnostics& d) {
    return d.rank < d.columns || d.conditionNumber() > kNearSingularCondition;
}

/// RᵀR, RᵀT and (with diagnostics) R's column ranges, streamed block by block.
std::shared_ptr<SharedGram> streamGram(const RegressionProblem& problem,
                                       const LeastSquaresOptions& options) {
    GramAccumulator acc(problem.regressorDim(), problem.targetDim(), options.update);
    ColumnRanges ranges(options.diagnostics ? problem.regressorDim() : 0);
    Matrix r;
    Matrix t;
    for (Index first = 0; first < problem.rows(); first += options.blockRows) {
        throwIfCancelled(options.cancel);
        const Index count = std::min(options.blockRows, problem.rows() - first);
        problem.regressorBlock(first, count, r);
        problem.targetBlock(first, count, t);
        acc.add(r, t);
        reportFitProgress(double(first + count), double(problem.rows()));
        if (options.diagnostics)
            ranges.add(r);
    }
    auto streamed = std::make_shared<SharedGram>();
    streamed->rows = problem.rows();
    streamed->gram = acc.gram();
    streamed->cross = acc.cross();
    if (options.diagnostics)
        streamed->ranges = std::move(ranges);
    return streamed;
}

/// The Gram a fit of the thread's GramShareScope stored, when it is this problem's: the same
/// shape and, for a fit that keeps diagnostics, with R's column ranges.
/// `streamHere`: this fit streams the key's Gram for the others (then stores or abandons it).
std::shared_ptr<const SharedGram> sharedGramFor(const RegressionProblem& problem,
                                                const LeastSquaresOptions& options,
                                                bool* streamHere) {
    const GramShareScope* scope = GramShareScope::current();
    if (!scope)
        return nullptr;
    return scope->share()->take(
        scope->key(),
        [&](const SharedGram& g) {
            return g.rows == problem.rows() && g.gram.rows() == problem.regressorDim() &&
                   g.cross.cols() == problem.targetDim() && (!options.diagnostics || g.ranges);
        },
        streamHere);
}

/// Abandons the key's Gram unless it was stored: an exception (a cancel) while streaming must
/// not leave the fits that wait for it waiting.
class StreamingFor {
public:
    explicit StreamingFor(bool streaming) : scope_(streaming ? GramShareScope::current() : nullptr) {}
    ~StreamingFor() {
        if (scope_)
            scope_->share()->abandon(scope_->key());
    }
    StreamingFor(const StreamingFor&) = delete;
    StreamingFor& operator=(const StreamingFor&) = delete;
    void store(std::shared_ptr<const SharedGram> gram) {
        if (scope_)
            scope_->share()->store(scope_->key(), std::move(gram));
        scope_ = nullptr;
    }

private:
    const GramShareScope* scope_;
};

Matrix fitGramForm(const RegressionProblem& problem, const LeastSquaresOptions& options) {
    bool streamHere = false;
    std::shared_ptr<const SharedGram> normal = sharedGramFor(problem, options, &streamHere);
    if (!normal) {
        StreamingFor streaming(streamHere);
        std::shared_ptr<SharedGram> streamed = streamGram(problem, options);
        streaming.store(streamed);
        normal = std::move(streamed);
    }
    throwIfCancelled(options.cancel);
    const FitProgressStage solving("solving"); // one LAPACK call: no progress inside it
    const Matrix& gram = normal->gram;
    RegressionDiagnostics* d = options.diagnostics;
    if (!d)
        return solveGram(gram, normal->cross, options.ridge).transpose();
    *d = RegressionDiagnostics{};
    d->rows = problem.rows();
    d->columns = problem.regressorDim();
    Matrix w = solveGram(gram, normal->cross, options.ridge, d, normal.get()).transpose();
    normal->ranges->report(options.interceptColumn, *d);
    if (needsDependentScan(*d) && d->columns <= kDependentScanMaxColumns)
        d->dependentColumns = dependentColumns(gram, kGramEigenvalueCutoff * d->largestEigenvalue,
                                               kDiagnosticsNamedColumns);
    return w;
}

// W = Tᵀ (R Rᵀ + λI)⁺ R: the same minimum-norm (or ridge) solution, through K x K matrices only.
Matrix fitKernelForm(const RegressionProblem& problem, const LeastSquaresOptions& options) {
    const Index k = problem.rows();
    const Index block = options.blockRows;
    RegressionDiagnostics* d = options.diagnostics;
    ColumnRanges ranges(d ? problem.regressorDim() : 0);
    Matrix kernel = Matrix::Zero(k, k); // lower triangle of R Rᵀ
    Matrix ri;
    Matrix rj;
    for (Index i0 = 0; i0 < k; i0 += block) {
        const Index ni = std::min(block, k - i0);
        problem.regressorBlock(i0, ni, ri);
        if (d)
            ranges.add(ri);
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
    if (d) {
        *d = RegressionDiagnostics{};
        d->rows = k;
        d->columns = problem.regressorDim();
        d->kernelForm = true;
    }
    const Matrix x = [&] {
        const FitProgressStage solving("solving"); // one LAPACK call: no progress inside it
        return solveGram(kernel, targets, options.ridge, d);
    }();
    // R Rᵀ has R's nonzero eigenvalues, so its rank is R's; the dependent columns are named
    // from the Gram of R's first rank + a few columns, built in the pass that forms W (the
    // first columns beyond R's rank must hold the first dependent ones).
    const Index named =
        d ? std::min<Index>(problem.regressorDim(), d->rank + kDiagnosticsNamedColumns) : 0;
    const bool scan = d && needsDependentScan(*d) && named <= kDependentScanMaxColumns;
    Matrix leadingGram = scan ? Matrix::Zero(named, named) : Matrix();

    Matrix w = Matrix::Zero(problem.targetDim(), problem.regressorDim());
    for (Index i0 = 0; i0 < k; i0 += block) {
        throwIfCancelled(options.cancel);
        const Index ni = std::min(block, k - i0);
        problem.regressorBlock(i0, ni, ri);
        blas::gemm(blas::Op::Transpose, x.middleRows(i0, ni), blas::Op::None, ri, w, 1.0, 1.0);
        if (scan)
            blas::syrkLower(blas::Op::Transpose, ri.leftCols(named), leadingGram, 1.0);
    }
    if (d) {
        ranges.report(options.interceptColumn, *d);
        if (scan)
            d->dependentColumns =
                dependentColumns(leadingGram, kGramEigenvalueCutoff * d->largestEigenvalue,
                                 kDiagnosticsNamedColumns);
    }
    return w;
}

} // namespace

Matrix solveGram(const Matrix& gram, const Matrix& cross, double ridge,
                 RegressionDiagnostics* diagnostics) {
    return solveGram(gram, cross, ridge, diagnostics, nullptr);
}

Matrix solveGram(const Matrix& gram, const Matrix& cross, double ridge,
                 RegressionDiagnostics* diagnostics, const SharedGram* shared) {
    if (gram.rows() != gram.cols() || gram.rows() != cross.rows())
        throw NumericalError("solveGram: a " + std::to_string(gram.rows()) + " x " +
                             std::to_string(gram.cols()) + " Gram does not match a " +
                             std::to_string(cross.rows()) + "-row right-hand side");
    if (!(ridge >= 0.0))
        throw InputError("ridge (λ): must be >= 0, got " + std::to_string(ridge));
    if (!gram.allFinite() || !cross.allFinite())
        throw NumericalError("the normal equations hold a non-finite value (the lifted data "
                             "overflow: lower the degree or check the data)");
    if (diagnostics)
        diagnostics->ridge = ridge;
    if (ridge > 0.0) {
        if (diagnostics)
            recordRidgeSpectrum(gram, *diagnostics, shared);
        return solveRidge(gram, cross, ridge);
    }
    return solveMinNorm(gram, cross, diagnostics);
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
