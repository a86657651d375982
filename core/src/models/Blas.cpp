#include "koopman/models/Blas.h"

#include "koopman/Error.h"
#include "koopman/models/BlasThreads.h"

#include <cblas.h>
#include <lapacke.h>

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace koopman::blas {

namespace {

/// BLAS and LAPACK take 32-bit dimensions (Debian's OpenBLAS is not the ILP64 build).
blasint dim(Index n, const char* what) {
    if (n < 0 || n > INT_MAX)
        throw NumericalError(std::string("BLAS: ") + what + " of " + std::to_string(n) +
                             " exceeds the 32-bit BLAS interface");
    return static_cast<blasint>(n);
}

/// Leading dimension: BLAS requires ≥ max(1, rows) even for an empty operand.
blasint leading(Index outerStride, Index rows) {
    return dim(std::max<Index>({outerStride, rows, 1}), "a leading dimension");
}

CBLAS_TRANSPOSE trans(Op op) {
    return op == Op::Transpose ? CblasTrans : CblasNoTrans;
}

Index rowsOf(Op op, const Eigen::Ref<const Matrix>& m) {
    return op == Op::Transpose ? m.cols() : m.rows();
}
Index colsOf(Op op, const Eigen::Ref<const Matrix>& m) {
    return op == Op::Transpose ? m.rows() : m.cols();
}

void scale(Eigen::Ref<Matrix> c, double beta) {
    if (beta == 0.0)
        c.setZero();
    else if (beta != 1.0)
        c *= beta;
}

/// Columns of a result computed by one single-threaded BLAS call. The tiling depends on the
/// shape alone, never on the thread count, so that every fit gives the same bits whether it
/// runs alone on every core or beside other cells (OpenBLAS's own threading does not: its
/// split of a product changes the rounding).
constexpr Index kTileColumns = 256;

/// OpenBLAS itself stays single-threaded; parallelism is over tiles (forEachTile).
void pinOpenBlasToOneThread() {
    static std::once_flag once;
    std::call_once(once, [] { openblas_set_num_threads(1); });
}

/// body(first, count) for every tile of `columns` columns, on up to blasThreads() threads.
template <typename Body> void forEachTile(Index columns, const Body& body) {
    pinOpenBlasToOneThread();
    const Index tiles = (columns + kTileColumns - 1) / kTileColumns;
    const auto run = [&](Index tile) {
        const Index first = tile * kTileColumns;
        body(first, std::min(kTileColumns, columns - first));
    };
    const Index threads = std::min<Index>(tiles, blasThreads());
    if (threads <= 1) {
        for (Index tile = 0; tile < tiles; ++tile)
            run(tile);
        return;
    }
    std::atomic<Index> next{0};
    const auto work = [&] {
        for (Index tile = next++; tile < tiles; tile = next++)
            run(tile);
    };
    std::vector<std::thread> helpers;
    helpers.reserve(static_cast<std::size_t>(threads - 1));
    for (Index t = 1; t < threads; ++t)
        helpers.emplace_back(work);
    work();
    for (auto& h : helpers)
        h.join();
}

} // namespace

void gemm(Op opA, const Eigen::Ref<const Matrix>& a, Op opB, const Eigen::Ref<const Matrix>& b,
          Eigen::Ref<Matrix> c, double alpha, double beta) {
    const Index m = rowsOf(opA, a), k = colsOf(opA, a), n = colsOf(opB, b);
    if (rowsOf(opB, b) != k || c.rows() != m || c.cols() != n)
        throw NumericalError("BLAS gemm: a " + std::to_string(m) + " x " + std::to_string(k) +
                             " by " + std::to_string(rowsOf(opB, b)) + " x " + std::to_string(n) +
                             " product does not fit a " + std::to_string(c.rows()) + " x " +
                             std::to_string(c.cols()) + " result");
    if (m == 0 || n == 0)
        return;
    if (k == 0) {
        scale(c, beta);
        return;
    }
    const blasint rows = dim(m, "rows"), inner = dim(k, "inner dimension");
    const blasint lda = leading(a.outerStride(), a.rows()),
                  ldb = leading(b.outerStride(), b.rows());
    const blasint ldc = leading(c.outerStride(), c.rows());
    (void)dim(n, "columns");
    forEachTile(n, [&](Index first, Index count) {
        // Columns first… of op(B): columns of B, or rows of B when it enters transposed.
        const double* bTile = b.data() + (opB == Op::None ? first * ldb : first);
        cblas_dgemm(CblasColMajor, trans(opA), trans(opB), rows, static_cast<blasint>(count), inner,
                    alpha, a.data(), lda, bTile, ldb, beta, c.data() + first * ldc, ldc);
    });
}

void syrkLower(Op op, const Eigen::Ref<const Matrix>& a, Eigen::Ref<Matrix> c, double beta) {
    const Index n = rowsOf(op, a), k = colsOf(op, a);
    if (c.rows() != n || c.cols() != n)
        throw NumericalError("BLAS syrk: a rank update of side " + std::to_string(n) +
                             " does not fit a " + std::to_string(c.rows()) + " x " +
                             std::to_string(c.cols()) + " result");
    if (n == 0)
        return;
    if (k == 0) {
        if (beta != 1.0)
            c.triangularView<Eigen::Lower>() = beta * c;
        return;
    }
    const blasint rank = dim(k, "rank");
    (void)dim(n, "side");
    const blasint lda = leading(a.outerStride(), a.rows());
    const blasint ldc = leading(c.outerStride(), c.rows());
    // Panel first…first+count of the lower triangle: its diagonal block by DSYRK, the rows
    // below it by DGEMM. Vector j of the Gram is column j of A (AᵀA) or row j of A (A Aᵀ).
    const auto vectors = [&](Index j) { return a.data() + (op == Op::Transpose ? j * lda : j); };
    const CBLAS_TRANSPOSE left = op == Op::Transpose ? CblasTrans : CblasNoTrans;
    const CBLAS_TRANSPOSE right = op == Op::Transpose ? CblasNoTrans : CblasTrans;
    forEachTile(n, [&](Index first, Index count) {
        double* diagonal = c.data() + first * ldc + first;
        cblas_dsyrk(CblasColMajor, CblasLower, trans(op), static_cast<blasint>(count), rank, 1.0,
                    vectors(first), lda, beta, diagonal, ldc);
        const Index below = n - first - count;
        if (below > 0)
            cblas_dgemm(CblasColMajor, left, right, static_cast<blasint>(below),
                        static_cast<blasint>(count), rank, 1.0, vectors(first + count), lda,
                        vectors(first), lda, beta, diagonal + count, ldc);
    });
}

bool symmetricEigen(Matrix&& a, SymmetricEigen& out) {
    pinOpenBlasToOneThread();
    if (a.rows() != a.cols())
        throw NumericalError("BLAS eigen-decomposition: a " + std::to_string(a.rows()) + " x " +
                             std::to_string(a.cols()) + " matrix is not square");
    const blasint n = dim(a.rows(), "side");
    out.values.resize(n);
    out.vectors.resize(n, n);
    if (n == 0)
        return true;
    lapack_int found = 0;
    std::vector<lapack_int> support(2 * static_cast<std::size_t>(n));
    // ABSTOL = safe minimum: the eigenvalues to full relative accuracy where LAPACK can.
    const lapack_int info = LAPACKE_dsyevr(
        LAPACK_COL_MAJOR, 'V', 'A', 'L', n, a.data(), n, 0.0, 0.0, 0, 0, LAPACKE_dlamch('S'),
        &found, out.values.data(), out.vectors.data(), n, support.data());
    return info == 0 && found == n;
}

bool symmetricEigenvalues(Matrix&& a, Vector& values) {
    pinOpenBlasToOneThread();
    if (a.rows() != a.cols())
        throw NumericalError("BLAS eigenvalues: a " + std::to_string(a.rows()) + " x " +
                             std::to_string(a.cols()) + " matrix is not square");
    const blasint n = dim(a.rows(), "side");
    values.resize(n);
    if (n == 0)
        return true;
    lapack_int found = 0;
    std::vector<lapack_int> support(2 * static_cast<std::size_t>(n));
    double unused = 0.0;
    const lapack_int info =
        LAPACKE_dsyevr(LAPACK_COL_MAJOR, 'N', 'A', 'L', n, a.data(), n, 0.0, 0.0, 0, 0,
                       LAPACKE_dlamch('S'), &found, values.data(), &unused, 1, support.data());
    return info == 0 && found == n;
}

namespace {

/// The few-columns route of symmetricSpectralSolve: A = Q T Qᵀ (DSYTRD), T = Z Λ Zᵀ (DSTEMR,
/// as DSYEVR calls it), X = Q Z f(Λ) Zᵀ Qᵀ C with Q applied by DORMTR. False when a step
/// fails or A's scale would need DSYEVR's rescaling, so that the caller takes DSYEVR itself.
bool spectralSolveThroughReflectors(Matrix a, const Matrix& c, const SpectralWeights& weights,
                                    Matrix& x) {
    pinOpenBlasToOneThread();
    const blasint n = dim(a.rows(), "side");
    const blasint t = dim(c.cols(), "right-hand sides");
    // DSYEVR rescales a matrix whose largest entry lies outside [rmin, rmax]; leave those to it.
    const double safeMin = LAPACKE_dlamch('S'), eps = LAPACKE_dlamch('P');
    const double rmin = std::sqrt(safeMin / eps);
    const double rmax = std::min(std::sqrt(eps / safeMin), 1.0 / std::sqrt(std::sqrt(safeMin)));
    const double norm = LAPACKE_dlansy(LAPACK_COL_MAJOR, 'M', 'L', n, a.data(), n);
    if (norm > 0.0 && (norm < rmin || norm > rmax))
        return false;

    Vector diagonal(n), offDiagonal(n), tau(std::max<blasint>(n - 1, 1));
    if (LAPACKE_dsytrd(LAPACK_COL_MAJOR, 'L', n, a.data(), n, diagonal.data(), offDiagonal.data(),
                       tau.data()) != 0)
        return false;
    Vector lambda(n);
    Matrix z(n, n);
    std::vector<lapack_int> support(2 * static_cast<std::size_t>(n));
    lapack_int found = 0;
    lapack_logical relativeAccuracy = 1; // what DSYEVR asks for with ABSTOL = safe minimum
    if (LAPACKE_dstemr(LAPACK_COL_MAJOR, 'V', 'A', n, diagonal.data(), offDiagonal.data(), 0.0, 0.0,
                       0, 0, &found, lambda.data(), z.data(), n, n, support.data(),
                       &relativeAccuracy) != 0 ||
        found != n)
        return false;

    Matrix y = c; // Qᵀ C
    if (LAPACKE_dormtr(LAPACK_COL_MAJOR, 'L', 'L', 'T', n, t, a.data(), n, tau.data(), y.data(),
                       n) != 0)
        return false;
    Matrix projected(n, t); // f(Λ) Zᵀ Qᵀ C
    gemm(Op::Transpose, z, Op::None, y, projected);
    projected = weights(lambda).asDiagonal() * projected;
    gemm(Op::None, z, Op::None, projected, y);
    if (LAPACKE_dormtr(LAPACK_COL_MAJOR, 'L', 'L', 'N', n, t, a.data(), n, tau.data(), y.data(),
                       n) != 0)
        return false;
    x = std::move(y);
    return true;
}

} // namespace

bool symmetricSpectralSolve(const Matrix& a, const Matrix& c, const SpectralWeights& weights,
                            Matrix& x) {
    if (a.rows() != a.cols() || c.rows() != a.rows())
        throw NumericalError("BLAS spectral solve: a " + std::to_string(a.rows()) + " x " +
                             std::to_string(a.cols()) + " matrix does not match a " +
                             std::to_string(c.rows()) + "-row right-hand side");
    const Index n = a.rows();
    if (n == 0 || c.cols() == 0) {
        x = Matrix::Zero(n, c.cols());
        return true;
    }
    // Applying Q and Z to C costs about 8 n² t; forming V = Q Z costs 2 n³ and then 4 n² t.
    if (2 * c.cols() < n && spectralSolveThroughReflectors(a, c, weights, x))
        return true;
    SymmetricEigen eig;
    if (!symmetricEigen(Matrix(a), eig))
        return false;
    Matrix projected(n, c.cols());
    gemm(Op::Transpose, eig.vectors, Op::None, c, projected);
    projected = weights(eig.values).asDiagonal() * projected;
    x.resize(n, c.cols());
    gemm(Op::None, eig.vectors, Op::None, projected, x);
    return true;
}

bool generalEigenvalues(Matrix&& a, Eigen::VectorXcd& out) {
    pinOpenBlasToOneThread();
    if (a.rows() != a.cols())
        throw NumericalError("LAPACK eigenvalues: a " + std::to_string(a.rows()) + " x " +
                             std::to_string(a.cols()) + " matrix is not square");
    const blasint n = dim(a.rows(), "side");
    out.resize(n);
    if (n == 0)
        return true;
    Vector re(n), im(n);
    if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, a.data(), n, re.data(), im.data(), nullptr, 1,
                      nullptr, 1) != 0)
        return false;
    for (blasint i = 0; i < n; ++i)
        out(i) = {re(i), im(i)};
    return true;
}

bool choleskySolve(Matrix&& a, Matrix& b) {
    pinOpenBlasToOneThread();
    if (a.rows() != a.cols() || b.rows() != a.rows())
        throw NumericalError("BLAS Cholesky solve: a " + std::to_string(a.rows()) + " x " +
                             std::to_string(a.cols()) + " matrix does not match a " +
                             std::to_string(b.rows()) + "-row right-hand side");
    const blasint n = dim(a.rows(), "side");
    if (n == 0 || b.cols() == 0)
        return true;
    if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', n, a.data(), n) != 0)
        return false;
    return LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'L', n, dim(b.cols(), "right-hand sides"), a.data(), n,
                          b.data(), n) == 0;
}

bool thinSvd(Matrix&& a, SingularVectors which, ThinSvd& out) {
    pinOpenBlasToOneThread();
    const blasint rows = dim(a.rows(), "rows"), cols = dim(a.cols(), "columns");
    const blasint k = std::min(rows, cols);
    const bool left = which == SingularVectors::Left || which == SingularVectors::Both;
    const bool right = which == SingularVectors::Right || which == SingularVectors::Both;
    out.values.resize(k);
    out.u.resize(left ? rows : 0, left ? k : 0);
    out.v.resize(right ? cols : 0, right ? k : 0);
    if (k == 0) {
        out.u.setZero();
        out.v.setZero();
        return true;
    }
    if (!a.allFinite())
        return false;
    Matrix vt(right ? k : 1, right ? cols : 1);
    Vector superb(std::max<blasint>(1, k - 1));
    const lapack_int info = LAPACKE_dgesvd(
        LAPACK_COL_MAJOR, left ? 'S' : 'N', right ? 'S' : 'N', rows, cols, a.data(), rows,
        out.values.data(), left ? out.u.data() : nullptr, left ? rows : 1,
        right ? vt.data() : nullptr, right ? k : 1, superb.data());
    if (info != 0)
        return false;
    if (right)
        out.v = vt.transpose();
    return true;
}

bool householderInPlace(Eigen::Ref<Matrix> a) {
    pinOpenBlasToOneThread();
    const blasint rows = dim(a.rows(), "rows"), cols = dim(a.cols(), "columns");
    if (rows == 0 || cols == 0)
        return true;
    Vector tau(std::min(rows, cols));
    return LAPACKE_dgeqrf(LAPACK_COL_MAJOR, rows, cols, a.data(), leading(a.outerStride(), rows),
                          tau.data()) == 0;
}

std::string libraryInfo() {
    const char* config = openblas_get_config();
    const char* core = openblas_get_corename();
    return std::string(config ? config : "OpenBLAS") + " (" + (core ? core : "unknown core") + ")";
}

} // namespace koopman::blas
