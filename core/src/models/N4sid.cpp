#include "koopman/models/N4sid.h"

#include "koopman/Error.h"
#include "koopman/models/Blas.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace koopman {

namespace {

/// Relative threshold of every truncated solve here: far above rounding (~1e-15) so that the
/// exact rank deficiencies of noise-free data (Y_p is a function of U_p and the state) are
/// dropped instead of amplified, far below any singular value that carries signal.
constexpr double kRelativeRank = 1e-10;

/// The SVDs and QRs here are LAPACK's (blas::thinSvd, DGESVD; blas::householderInPlace,
/// DGEQRF): Eigen 3.4.0's BDCSVD returned NaN for the row space of [U_f; W_p] of exact data (a
/// wide, exactly rank-deficient block of the LQ factor), where DGESVD's QR iteration does not;
/// and Eigen's decompositions instantiated here were a large part of this file's compile time
/// (docs/sanitizers-and-fuzzing.md).

/// Rows of a data matrix handed to one Householder QR of the streamed factorization.
constexpr Index kBlockRows = 2048;

void throwIfCancelled(CancelFlag cancel) {
    if (cancel && cancel->load())
        throw CancelledError("ssm: fit cancelled");
}

/// @brief R of the QR of a tall matrix given block of rows by block of rows (so the data
/// matrix never exists whole): R_new = triangle(QR([R_old; block])).
///
/// One buffer holds R in its top `cols` rows and the next block below; the QR runs in place
/// (LAPACK DGEQRF on the buffer), so no block allocates: the blocks are megabytes, and allocating
/// them anew each time spent more in page faults than in the factorization.
class TriangularAccumulator {
public:
    TriangularAccumulator(Index cols, Index blockRows)
        : cols_(cols), blockRows_(blockRows), work_(Matrix::Zero(cols + blockRows, cols)) {}

    [[nodiscard]] Index capacity() const { return blockRows_; }
    /// Rows [first, first + count) of the block being filled.
    [[nodiscard]] auto rows(Index first, Index count) {
        return work_.middleRows(cols_ + first, count);
    }

    /// Folds the first `filled` rows of the block into R.
    void absorb(Index filled) {
        if (filled == 0)
            return;
        if (!blas::householderInPlace(work_.topRows(cols_ + filled)))
            throw NumericalError("ssm: the QR of the block-Hankel data failed");
        work_.topRows(cols_).triangularView<Eigen::StrictlyLower>().setZero();
    }

    /// cols x cols upper triangle.
    [[nodiscard]] Matrix triangle() const { return work_.topRows(cols_); }

private:
    Index cols_;
    Index blockRows_;
    Matrix work_;
};

/// The thin SVD of M, or a NumericalError naming the block that failed.
blas::ThinSvd svdOf(const Matrix& M, blas::SingularVectors which) {
    blas::ThinSvd svd;
    if (!blas::thinSvd(Matrix(M), which, svd))
        throw NumericalError("ssm: the SVD of a " + std::to_string(M.rows()) + " x " +
                             std::to_string(M.cols()) +
                             " block of the identification did not converge "
                             "(or the block holds a non-finite value)");
    return svd;
}

/// Min-norm X of M X = rhs with singular values below kRelativeRank·σ_max of M dropped.
Matrix truncatedSolve(const Matrix& M, const Matrix& rhs) {
    const blas::ThinSvd svd = svdOf(M, blas::SingularVectors::Both);
    const Vector& sigma = svd.values;
    Matrix x = Matrix::Zero(M.cols(), rhs.cols());
    if (sigma.size() == 0 || sigma(0) <= 0.0)
        return x;
    const double tol = kRelativeRank * sigma(0);
    Vector inverse = Vector::Zero(sigma.size());
    for (Index i = 0; i < sigma.size(); ++i)
        if (sigma(i) > tol)
            inverse(i) = 1.0 / sigma(i);
    x = svd.v * inverse.asDiagonal() * (svd.u.transpose() * rhs);
    return x;
}

/// One Hankel column t of a segment, ordered [U_f; U_p; Y_p; Y_f] (block row r of U holds
/// u_{t+r}): the order the LQ needs so that L22 is the past seen orthogonally to U_f.
template <typename Row> void hankelRow(const IoSegment& seg, Index t, int s, Row&& out) {
    const Index m = seg.u.cols(), n = seg.y.cols();
    Index c = 0;
    for (int r = s; r < 2 * s; ++r)
        for (Index j = 0; j < m; ++j)
            out(c++) = seg.u(t + r, j);
    for (int r = 0; r < s; ++r)
        for (Index j = 0; j < m; ++j)
            out(c++) = seg.u(t + r, j);
    for (int r = 0; r < s; ++r)
        for (Index j = 0; j < n; ++j)
            out(c++) = seg.y(t + r, j);
    for (int r = s; r < 2 * s; ++r)
        for (Index j = 0; j < n; ++j)
            out(c++) = seg.y(t + r, j);
}

/// R of the LQ of the stacked block-Hankel data (columns of every segment concatenated, never
/// a column across two segments), computed as the QR of its transpose, streamed.
Matrix hankelTriangle(const std::vector<IoSegment>& segments, int s, Index m, Index n,
                      Index& columns, CancelFlag cancel) {
    const Index width = 2 * s * (m + n);
    TriangularAccumulator acc(width, kBlockRows);
    Index filled = 0;
    columns = 0;
    for (const IoSegment& seg : segments) {
        const Index count = seg.u.rows() - 2 * s + 1;
        for (Index t = 0; t < count; ++t) {
            hankelRow(seg, t, s, acc.rows(filled, 1).row(0));
            ++columns;
            if (++filled == acc.capacity()) {
                acc.absorb(filled);
                filled = 0;
                throwIfCancelled(cancel);
            }
        }
    }
    acc.absorb(filled);
    return acc.triangle();
}

void checkSegments(const std::vector<IoSegment>& segments) {
    if (segments.empty())
        throw InputError("ssm: no training part to identify from");
    const Index m = segments.front().u.cols(), n = segments.front().y.cols();
    if (m < 1 || n < 1)
        throw InputError("ssm: needs at least one input and one output channel");
    for (std::size_t p = 0; p < segments.size(); ++p) {
        const IoSegment& seg = segments[p];
        if (seg.u.cols() != m || seg.y.cols() != n || seg.u.rows() != seg.y.rows())
            throw InputError("ssm: training part " + std::to_string(p) +
                             " has inconsistent input/output shapes");
        if (!seg.u.allFinite() || !seg.y.allFinite())
            throw InputError("ssm: training part " + std::to_string(p) +
                             " holds a non-finite value");
    }
    // An input that is identically zero after mean removal excites nothing: B and D of that
    // channel are not identifiable, and saying so beats a silent zero column.
    // The range is what counts: mean removal leaves rounding residue (~1e-17) in a constant.
    for (Index j = 0; j < m; ++j) {
        double low = std::numeric_limits<double>::infinity(), high = -low;
        for (const IoSegment& seg : segments)
            if (seg.u.rows() > 0) {
                low = std::min(low, seg.u.col(j).minCoeff());
                high = std::max(high, seg.u.col(j).maxCoeff());
            }
        if (!(high - low > 1e-12 * std::max({1.0, std::abs(low), std::abs(high)})))
            throw NumericalError("ssm: input channel " + std::to_string(j + 1) +
                                 " is constant over all training samples; N4SID needs an "
                                 "exciting input");
    }
}

} // namespace

int orderFromGap(const Vector& singularValues) {
    const Index count = std::min<Index>(10, singularValues.size());
    if (count < 2)
        return 1;
    // Below ε·σ_1 a singular value is rounding, not signal: all such values count as equal, so
    // the noise floor of exact data (σ_5 ~ 1e-15, σ_6 ~ 1e-17, …) never wins over a real gap.
    const double floor = std::max(std::numeric_limits<double>::epsilon() * singularValues(0),
                                  std::numeric_limits<double>::min());
    int best = 1;
    double bestGap = -std::numeric_limits<double>::infinity();
    for (Index i = 0; i + 1 < count; ++i) {
        const double gap = std::log(std::max(singularValues(i), floor)) -
                           std::log(std::max(singularValues(i + 1), floor));
        if (gap > bestGap) {
            bestGap = gap;
            best = static_cast<int>(i + 1);
        }
    }
    return best;
}

int maximalOrder(int blockRows, int outputs) {
    return (blockRows - 1) * outputs;
}

namespace {

/// Orthonormal basis (columns) of the row space of M: its right singular vectors whose
/// singular values exceed kRelativeRank·σ_max. Every projection below is a projection onto the
/// row space of some rows of the LQ factor, so a rank-deficient block (an input that is not
/// persistently exciting of order 2s, exact data) drops its null directions instead of
/// turning rounding into signal.
Matrix rowSpace(const Matrix& M) {
    const blas::ThinSvd svd = svdOf(M, blas::SingularVectors::Right);
    const Vector& sigma = svd.values;
    Index rank = 0;
    if (sigma.size() > 0 && sigma(0) > 0.0)
        while (rank < sigma.size() && sigma(rank) > kRelativeRank * sigma(0))
            ++rank;
    return svd.v.leftCols(rank);
}

/// Rows of X projected onto the row space of B (both in the coordinates of the LQ factor:
/// H = L Qᵀ with Q orthonormal, so the geometry of data rows is that of the rows of L).
Matrix projectOnto(const Matrix& X, const Matrix& B) {
    const Matrix basis = rowSpace(B);
    return (X * basis) * basis.transpose();
}

Matrix stacked(const Matrix& top, const Matrix& bottom) {
    Matrix out(top.rows() + bottom.rows(), top.cols());
    out << top, bottom;
    return out;
}

} // namespace

N4sidSubspace n4sidSubspace(const Matrix& L, int s, Index m, Index n) {
    const Index iu = s * m, iw = s * (m + n), iy = s * n;
    const Matrix Uf = L.middleRows(0, iu);
    const Matrix Wp = L.middleRows(iu, iw);
    const Matrix Yf = L.middleRows(iu + iw, iy);
    // SLICOT IB01ND, METH = 'N': the residuals of W_p and Y_f after their least-squares fit by
    // U_f, r1 = W_p Π⊥ and r2 = Y_f Π⊥, and P = r2 projected onto the rows of r1 (the oblique
    // projection Y_f /_{U_f} W_p with the U_f directions removed); its left singular vectors
    // span the extended observability matrix.
    const Matrix r1 = Wp - projectOnto(Wp, Uf);
    const Matrix r2 = Yf - projectOnto(Yf, Uf);
    const blas::ThinSvd svd = svdOf(projectOnto(r2, r1), blas::SingularVectors::Left);
    return {svd.u, svd.values};
}

void systemFromStateRegression(const Matrix& L, const Matrix& gamma, int s, Index m, Index n,
                               Matrix& A, Matrix& C) {
    const Index iu = s * m, iw = s * (m + n), iy = s * n;
    const Index nx = gamma.cols();
    const Matrix Uf = L.middleRows(0, iu);
    const Matrix Yf = L.middleRows(iu + iw, iy);
    const Matrix past = L.topRows(iu + iw); // [U_f; U_p; Y_p]
    // SLICOT IB01PD, METH = 'N'. The state sequences, implicitly: X_s = Γ⁺ (Y_f projected on
    // [U_f; W_p]) and X_{s+1} = Γ_up⁺ (Y_{s+1|2s-1} projected on [U_f; W_p; Y_{s|s}]), Γ_up
    // the first (s−1)·n rows of Γ. Γ has orthonormal columns, so Γ⁺ = Γᵀ.
    const Matrix state = gamma.transpose() * projectOnto(Yf, past);
    const Matrix yNow = Yf.topRows(n); // Y_{s|s}
    const Matrix state1 = truncatedSolve(gamma.topRows(iy - n),
                                         projectOnto(Yf.bottomRows(iy - n), stacked(past, yNow)));
    // [X_{s+1}; Y_{s|s}] = [A K1; C K2] [X_s; U_f] in least squares: the whole U_f block is
    // a regressor, so the part of the projections along the future inputs is absorbed there
    // (and B, D are fitted afterwards by output error, fitInputMatrices).
    const Matrix regressors = stacked(state, Uf);
    const Matrix targets = stacked(state1, yNow);
    const Matrix theta = truncatedSolve(regressors.transpose(), targets.transpose()).transpose();
    A = theta.topLeftCorner(nx, nx);
    C = theta.bottomLeftCorner(n, nx);
}

namespace {

/// @brief One segment's share of the B/D regression after its own x0 is eliminated.
///
/// The regression is block-angular: x0 of segment p appears only in p's rows. QR of p's
/// columns [x0 | vec B, vec D | y] gives [R11 R12 z1; 0 R22 z2]; the SVD R11 = U S Vᵀ (rank r)
/// splits the first rows into r that fix x0 for any θ = (vec B, vec D) and nx − r that only
/// constrain θ. The θ rows of every segment go to one small global triangle, so the work is
/// linear in the number of parts instead of cubic (a session cut by many gaps).
struct SegmentFactor {
    Matrix solveRows; ///< r x (nx + shared + 1): U_rᵀ [R11 R12 z1]
    Matrix thetaRows; ///< rows [R'12 z'1] of rank-deficient directions and [R22 z2]
    Matrix pinvR11;   ///< V_r S_r⁻¹ (nx x r)
};

SegmentFactor factorSegment(const Matrix& R, Index nx, Index shared) {
    const Index cols = nx + shared + 1;
    const Matrix top = R.topRows(nx);
    const blas::ThinSvd svd = svdOf(top.leftCols(nx), blas::SingularVectors::Both); // square
    const Vector& sigma = svd.values;
    Index rank = 0;
    if (sigma.size() > 0 && sigma(0) > 0.0)
        while (rank < sigma.size() && sigma(rank) > kRelativeRank * sigma(0))
            ++rank;
    const Matrix rotated = svd.u.transpose() * top; // rows along U's columns
    SegmentFactor f;
    f.solveRows = rotated.topRows(rank);
    f.pinvR11 = svd.v.leftCols(rank) * sigma.head(rank).cwiseInverse().asDiagonal();
    f.thetaRows.resize(nx - rank + shared + 1, shared + 1);
    f.thetaRows << rotated.bottomRows(nx - rank).rightCols(shared + 1),
        R.bottomRows(cols - nx).rightCols(shared + 1);
    return f;
}

} // namespace

void fitInputMatrices(const std::vector<IoSegment>& segments, const Matrix& A, const Matrix& C,
                      Matrix& B, Matrix& D, std::vector<Vector>& initialStates, CancelFlag cancel) {
    const Index nx = A.rows(), n = C.rows(), m = segments.front().u.cols();
    const Index nb = nx * m, nd = n * m, shared = nb + nd;
    // Columns of one segment's regression: its x0, vec(B) and vec(D) (column-major), then y.
    const Index stepsPerBlock = std::max<Index>(1, kBlockRows / n);
    std::vector<Matrix> sensitivity(static_cast<std::size_t>(m));
    Matrix next(nx, nx);
    std::vector<SegmentFactor> factors;
    TriangularAccumulator global(shared + 1, nx + shared + 1);

    for (std::size_t p = 0; p < segments.size(); ++p) {
        const IoSegment& seg = segments[p];
        TriangularAccumulator local(nx + shared + 1, stepsPerBlock * n);
        Matrix power = Matrix::Identity(nx, nx); // A^k
        for (auto& S : sensitivity)
            S = Matrix::Zero(nx, nx); // Σ_{τ<k} u_{τ,j} A^{k-1-τ}
        Index filled = 0;
        for (Index k = 0; k < seg.u.rows(); ++k) {
            auto rows = local.rows(filled * n, n);
            rows.setZero();
            rows.leftCols(nx).noalias() = C * power;
            for (Index j = 0; j < m; ++j) {
                rows.middleCols(nx + j * nx, nx).noalias() =
                    C * sensitivity[static_cast<std::size_t>(j)];
                for (Index r = 0; r < n; ++r)
                    rows(r, nx + nb + j * n + r) = seg.u(k, j);
            }
            rows.col(nx + shared) = seg.y.row(k).transpose();
            if (!rows.allFinite())
                throw NumericalError("ssm: the identified A is unstable enough that the "
                                     "regression for B and D overflows (training part " +
                                     std::to_string(p) + ", row " + std::to_string(k) + ")");
            for (Index j = 0; j < m; ++j) {
                Matrix& S = sensitivity[static_cast<std::size_t>(j)];
                next.noalias() = A * S;
                next.diagonal().array() += seg.u(k, j);
                S.swap(next);
            }
            next.noalias() = A * power;
            power.swap(next);
            if (++filled == stepsPerBlock) {
                local.absorb(filled * n);
                filled = 0;
                throwIfCancelled(cancel);
            }
        }
        local.absorb(filled * n);
        factors.push_back(factorSegment(local.triangle(), nx, shared));
        const Matrix& thetaRows = factors.back().thetaRows;
        global.rows(0, thetaRows.rows()) = thetaRows;
        global.absorb(thetaRows.rows());
    }

    const Matrix R = global.triangle();
    const Vector theta =
        truncatedSolve(R.topLeftCorner(shared, shared), R.col(shared).head(shared));
    B = Eigen::Map<const Matrix>(theta.data(), nx, m);
    D = Eigen::Map<const Matrix>(theta.data() + nb, n, m);
    initialStates.clear();
    for (const SegmentFactor& f : factors) {
        // r rows: S_r V_rᵀ x0 = z − R12' θ, so x0 = V_r S_r⁻¹ (z − R12' θ) (min-norm).
        const Vector rhs =
            f.solveRows.col(nx + shared) - f.solveRows.middleCols(nx, shared) * theta;
        initialStates.emplace_back(f.pinvR11 * rhs);
    }
}

N4sidResult identifyN4sid(const std::vector<IoSegment>& segments, const N4sidOptions& options,
                          CancelFlag cancel) {
    checkSegments(segments);
    const int s = options.blockRows;
    const Index m = segments.front().u.cols(), n = segments.front().y.cols();
    const int maxOrder = maximalOrder(s, static_cast<int>(n));
    if (options.order < 0 || options.order > maxOrder)
        throw InputError("ssm: order " + std::to_string(options.order) + " is out of range 1.." +
                         std::to_string(maxOrder) + " (0 = automatic) for " + std::to_string(n) +
                         " output(s) and s = " + std::to_string(s) + " block rows");

    Index columns = 0;
    const Matrix R = hankelTriangle(segments, s, m, n, columns, cancel);
    const Index width = 2 * s * (m + n);
    if (columns < width)
        throw InputError("ssm: N4SID with s = " + std::to_string(s) +
                         " block rows needs at least " + std::to_string(width) +
                         " Hankel columns (each training part of K " + "samples gives K - " +
                         std::to_string(2 * s - 1) + "), the training " + "parts give " +
                         std::to_string(columns));

    // H = L Qᵀ with L = Rᵀ, blocks [U_f; U_p; Y_p; Y_f]: every row of H is a row of L in the
    // orthonormal coordinates Qᵀ, so all projections are computed on L (2s(m+n) columns)
    // instead of the data.
    const Matrix L = R.transpose();
    const N4sidSubspace subspace = n4sidSubspace(L, s, m, n);
    N4sidResult result;
    result.singularValues = subspace.singularValues;
    if (result.singularValues.size() == 0 || !(result.singularValues(0) > 0.0))
        throw NumericalError("ssm: the oblique projection of the future outputs is zero "
                             "(the outputs do not depend on the past data)");
    const int order = options.order > 0 ? options.order : orderFromGap(result.singularValues);

    LtiSystem& sys = result.system;
    systemFromStateRegression(L, subspace.leftVectors.leftCols(order), s, m, n, sys.A, sys.C);
    throwIfCancelled(cancel);
    fitInputMatrices(segments, sys.A, sys.C, sys.B, sys.D, result.initialStates, cancel);
    if (!sys.A.allFinite() || !sys.B.allFinite() || !sys.C.allFinite() || !sys.D.allFinite())
        throw NumericalError("ssm: identification produced non-finite matrices");
    return result;
}

} // namespace koopman
