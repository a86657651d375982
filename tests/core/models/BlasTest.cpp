// The BLAS/LAPACK kernels of a fit against Eigen's own arithmetic: products of every
// transpose combination on strided blocks, rank updates that leave the upper triangle alone,
// the symmetric eigen-decomposition reading the lower triangle only, the Cholesky solve and
// its refusal of an indefinite matrix; and the thread split that keeps parallel fits from
// oversubscribing the cores.
#include "koopman/models/Blas.h"
#include "ModelTestSystems.h"
#include "TestSupport.h"
#include "koopman/Error.h"
#include "koopman/models/BlasThreads.h"

#include <QObject>
#include <QtTest>

#include <limits>
#include <tuple>

using namespace koopman;
using blas::Op;

namespace {
Matrix applied(Op op, const Matrix& m) {
    return op == Op::Transpose ? Matrix(m.transpose()) : m;
}
} // namespace

class BlasTest : public QObject {
    Q_OBJECT
private slots:
    void gemmMatchesEigen_data() {
        QTest::addColumn<int>("opA");
        QTest::addColumn<int>("opB");
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
                QTest::addRow("op(A)=%s op(B)=%s", a ? "At" : "A", b ? "Bt" : "B") << a << b;
    }
    // C = 0.5 op(A) op(B) − 2 C on blocks inside larger matrices (outer stride ≠ rows).
    void gemmMatchesEigen() {
        QFETCH(int, opA);
        QFETCH(int, opB);
        const Op oa = opA ? Op::Transpose : Op::None, ob = opB ? Op::Transpose : Op::None;
        const Matrix bigA = kwmodels::uniform(20, 20, -1, 1, 11);
        const Matrix bigB = kwmodels::uniform(20, 20, -1, 1, 12);
        const Matrix a = bigA.block(2, 3, opA ? 7 : 5, opA ? 5 : 7); // op(A): 5 x 7
        const Matrix b = bigB.block(1, 1, opB ? 4 : 7, opB ? 7 : 4); // op(B): 7 x 4
        Matrix c = kwmodels::uniform(15, 15, -1, 1, 13);
        Matrix expected = c;
        expected.block(3, 2, 5, 4) =
            0.5 * applied(oa, a) * applied(ob, b) - 2.0 * expected.block(3, 2, 5, 4);
        blas::gemm(oa, bigA.block(2, 3, a.rows(), a.cols()), ob,
                   bigB.block(1, 1, b.rows(), b.cols()), c.block(3, 2, 5, 4), 0.5, -2.0);
        QVERIFY((c - expected).norm() <= 1e-14 * expected.norm());
    }

    void gemmRejectsMismatchedShapes() {
        Matrix c(3, 3);
        QVERIFY_THROWS_EXCEPTION(NumericalError, blas::gemm(Op::None, Matrix::Ones(3, 2), Op::None,
                                                            Matrix::Ones(3, 3), c));
    }

    void gemmWithEmptyInnerDimensionScales() {
        Matrix c = Matrix::Ones(2, 3);
        blas::gemm(Op::None, Matrix(2, 0), Op::None, Matrix(0, 3), c, 1.0, 3.0);
        QVERIFY(c.isApprox(3.0 * Matrix::Ones(2, 3)));
    }

    void syrkFillsTheLowerTriangleOnly_data() {
        QTest::addColumn<int>("op");
        QTest::newRow("AtA (Gram of rows)") << 1;
        QTest::newRow("AAt (kernel)") << 0;
    }
    void syrkFillsTheLowerTriangleOnly() {
        QFETCH(int, op);
        const Op o = op ? Op::Transpose : Op::None;
        const Matrix a = kwmodels::uniform(9, 6, -1, 1, 14);
        const Index side = op ? 6 : 9;
        Matrix c = Matrix::Constant(side, side, 7.0);
        blas::syrkLower(o, a, c, 1.0);
        const Matrix product = applied(o, a) * applied(o, a).transpose();
        for (Index j = 0; j < side; ++j)
            for (Index i = 0; i < side; ++i) {
                if (i >= j)
                    KW_EXPECT_NEAR(c(i, j), product(i, j) + 7.0, 1e-13);
                else
                    QCOMPARE(c(i, j), 7.0);
            }
    }

    // A = Q diag(d) Qᵀ with known d (a zero among them); the upper triangle holds garbage
    // that must not be read.
    void symmetricEigenOfAKnownSpectrum() {
        const Index n = 8;
        const Eigen::HouseholderQR<Matrix> qr(kwmodels::uniform(n, n, -1, 1, 15));
        const Matrix q = qr.householderQ();
        Vector d(n);
        d << -3.0, 0.0, 1e-3, 0.5, 1.0, 2.0, 4.0, 10.0;
        Matrix a = q * d.asDiagonal() * q.transpose();
        const Matrix exact = a;
        a.triangularView<Eigen::StrictlyUpper>().setConstant(1e6);
        blas::SymmetricEigen eig;
        QVERIFY(blas::symmetricEigen(std::move(a), eig));
        for (Index i = 0; i < n; ++i)
            KW_EXPECT_NEAR(eig.values(i), d(i), 1e-13);
        const Matrix& v = eig.vectors;
        QVERIFY((v.transpose() * v - Matrix::Identity(n, n)).norm() <= 1e-13);
        QVERIFY((v * eig.values.asDiagonal() * v.transpose() - exact).norm() <=
                1e-13 * exact.norm());
    }

    void spectralSolveAppliesThePseudoInverse_data() {
        QTest::addColumn<int>("columns");
        QTest::newRow("few columns: through the reflectors") << 2;
        QTest::newRow("many columns: through the eigenvectors") << 12;
    }
    // A rank-6 Gram of side 12: X = V Λ⁺ Vᵀ C with the six zero eigenvalues discarded equals
    // the pseudo-inverse Eigen's complete orthogonal decomposition gives, on either route.
    void spectralSolveAppliesThePseudoInverse() {
        QFETCH(int, columns);
        const Matrix r = kwmodels::uniform(30, 6, -1, 1, 18) * kwmodels::uniform(6, 12, -1, 1, 19);
        const Matrix gram = r.transpose() * r;
        const Matrix c = kwmodels::uniform(12, columns, -1, 1, 20);
        const auto pseudoInverse = [](const Vector& lambda) {
            Vector w = Vector::Zero(lambda.size());
            for (Index i = 0; i < lambda.size(); ++i)
                if (lambda(i) >= 1e-10 * lambda(lambda.size() - 1))
                    w(i) = 1.0 / lambda(i);
            return w;
        };
        Matrix x;
        QVERIFY(blas::symmetricSpectralSolve(gram, c, pseudoInverse, x));
        const Matrix expected = gram.completeOrthogonalDecomposition().pseudoInverse() * c;
        QVERIFY((x - expected).norm() <= 1e-9 * expected.norm());
    }

    // A = U diag(σ) Vᵀ built from known orthonormal factors and σ (a rank deficiency among
    // them), tall and wide: the values come back descending and exact, the vectors
    // orthonormal, and U diag(σ) Vᵀ rebuilds A.
    void thinSvdOfAKnownFactorization_data() {
        QTest::addColumn<int>("rows");
        QTest::addColumn<int>("cols");
        QTest::newRow("tall 9x4") << 9 << 4;
        QTest::newRow("wide 3x7") << 3 << 7;
        QTest::newRow("square 5x5") << 5 << 5;
    }
    void thinSvdOfAKnownFactorization() {
        QFETCH(int, rows);
        QFETCH(int, cols);
        const Index k = std::min(rows, cols);
        const Matrix u = Eigen::HouseholderQR<Matrix>(kwmodels::uniform(rows, rows, -1, 1, 21))
                             .householderQ() * Matrix::Identity(rows, k);
        const Matrix v = Eigen::HouseholderQR<Matrix>(kwmodels::uniform(cols, cols, -1, 1, 22))
                             .householderQ() * Matrix::Identity(cols, k);
        Vector sigma = Vector::LinSpaced(k, 5.0, 1.0);
        sigma(k - 1) = 0.0; // exactly rank-deficient
        const Matrix a = u * sigma.asDiagonal() * v.transpose();
        blas::ThinSvd svd;
        QVERIFY(blas::thinSvd(Matrix(a), blas::SingularVectors::Both, svd));
        QCOMPARE(svd.values.size(), k);
        for (Index i = 0; i < k; ++i)
            KW_EXPECT_NEAR(svd.values(i), sigma(i), 1e-13);
        QCOMPARE(svd.u.rows(), Index(rows));
        QCOMPARE(svd.v.rows(), Index(cols));
        QVERIFY((svd.u.transpose() * svd.u - Matrix::Identity(k, k)).norm() <= 1e-13);
        QVERIFY((svd.v.transpose() * svd.v - Matrix::Identity(k, k)).norm() <= 1e-13);
        QVERIFY((svd.u * svd.values.asDiagonal() * svd.v.transpose() - a).norm() <= 1e-13);

        blas::ThinSvd left, right;
        QVERIFY(blas::thinSvd(Matrix(a), blas::SingularVectors::Left, left));
        QVERIFY(blas::thinSvd(Matrix(a), blas::SingularVectors::Right, right));
        QCOMPARE(left.u.cols(), k);
        QCOMPARE(left.v.size(), Index(0));
        QCOMPARE(right.v.cols(), k);
        QCOMPARE(right.u.size(), Index(0));
        QVERIFY((left.values - svd.values).norm() <= 1e-13);
    }

    void thinSvdRefusesNonFiniteAndTakesEmpty() {
        Matrix bad = Matrix::Ones(3, 2);
        bad(1, 1) = std::numeric_limits<double>::quiet_NaN();
        blas::ThinSvd svd;
        QVERIFY(!blas::thinSvd(std::move(bad), blas::SingularVectors::Both, svd));
        QVERIFY(blas::thinSvd(Matrix(4, 0), blas::SingularVectors::Both, svd));
        QCOMPARE(svd.values.size(), Index(0));
        QCOMPARE(svd.u.rows(), Index(4));
        QCOMPARE(svd.u.cols(), Index(0));
    }

    // The QR runs on a block of a larger buffer (outer stride > rows), as N4SID's streamed
    // triangle does: R's upper triangle satisfies RᵀR = AᵀA, and nothing outside the block
    // changes.
    void householderInPlaceOnAStridedBlock() {
        const Index rows = 12, cols = 5;
        Matrix buffer = Matrix::Constant(rows + 3, cols + 1, 7.0);
        const Matrix a = kwmodels::uniform(rows, cols, -1, 1, 23);
        buffer.topLeftCorner(rows, cols) = a;
        QVERIFY(blas::householderInPlace(buffer.topLeftCorner(rows, cols)));
        const Matrix r = buffer.topLeftCorner(cols, cols).triangularView<Eigen::Upper>();
        QVERIFY((r.transpose() * r - a.transpose() * a).norm() <= 1e-12 * a.squaredNorm());
        QVERIFY((buffer.bottomRows(3).array() == 7.0).all());
        QVERIFY((buffer.rightCols(1).array() == 7.0).all());
    }

    void choleskySolvesAPositiveDefiniteSystem() {
        const Matrix r = kwmodels::uniform(20, 5, -1, 1, 16);
        Matrix a = r.transpose() * r + Matrix::Identity(5, 5);
        const Matrix exact = a;
        a.triangularView<Eigen::StrictlyUpper>().setZero();
        const Matrix b = kwmodels::uniform(5, 3, -1, 1, 17);
        Matrix x = b;
        QVERIFY(blas::choleskySolve(std::move(a), x));
        QVERIFY((exact * x - b).norm() <= 1e-13 * b.norm());
    }

    void choleskyRefusesAnIndefiniteMatrix() {
        Matrix a(2, 2);
        a << 1.0, 0.0, 0.0, -1.0;
        Matrix b = Matrix::Ones(2, 1);
        QVERIFY(!blas::choleskySolve(std::move(a), b));
        QVERIFY(b.isApprox(Matrix::Ones(2, 1)));
    }

    void threadSplitTable_data() {
        QTest::addColumn<int>("cores");
        QTest::addColumn<int>("cells");
        QTest::addColumn<int>("threads");
        QTest::newRow("a lone fit uses every core") << 2 << 1 << 2;
        QTest::newRow("two cells on two cores") << 2 << 2 << 1;
        QTest::newRow("more cells than cores") << 2 << 8 << 1;
        QTest::newRow("three cells on eight cores") << 8 << 3 << 2;
        QTest::newRow("four cells on sixteen cores") << 16 << 4 << 4;
        QTest::newRow("unknown core count") << 0 << 0 << 1;
    }
    void threadSplitTable() {
        QFETCH(int, cores);
        QFETCH(int, cells);
        QFETCH(int, threads);
        QCOMPARE(blasThreadsPerCell(cores, cells), threads);
    }

    // Never oversubscribed while cells ≤ cores, and no core left idle that a whole extra
    // thread per cell could use.
    void threadSplitNeverOversubscribes() {
        for (int cores = 1; cores <= 64; ++cores)
            for (int cells = 1; cells <= cores; ++cells) {
                const int t = blasThreadsPerCell(cores, cells);
                QVERIFY(t >= 1);
                QVERIFY(cells * t <= cores);
                QVERIFY(cells * (t + 1) > cores);
            }
    }

    // Several tiles on one, two or three threads: the same bits, so that a fit alone on every
    // core and the same fit beside other sweep cells report the same numbers.
    void resultsDoNotDependOnTheThreadCount() {
        const Matrix r = kwmodels::uniform(300, 600, -1, 1, 21);
        const Matrix t = kwmodels::uniform(300, 700, -1, 1, 22);
        const auto compute = [&](int threads) {
            const ScopedBlasThreads scope(threads);
            Matrix gram = Matrix::Zero(600, 600), kernel = Matrix::Zero(300, 300);
            Matrix cross(600, 700);
            blas::syrkLower(Op::Transpose, r, gram, 0.0);
            blas::syrkLower(Op::None, r, kernel, 0.0);
            blas::gemm(Op::Transpose, r, Op::None, t, cross);
            return std::make_tuple(gram, kernel, cross);
        };
        const auto one = compute(1);
        for (int threads : {2, 3}) {
            const auto many = compute(threads);
            QVERIFY(std::get<0>(many) == std::get<0>(one));
            QVERIFY(std::get<1>(many) == std::get<1>(one));
            QVERIFY(std::get<2>(many) == std::get<2>(one));
        }
        const Matrix exact = r.transpose() * r;
        QVERIFY((Matrix(std::get<0>(one).selfadjointView<Eigen::Lower>()) - exact).norm() <=
                1e-13 * exact.norm());
    }

    void scopedThreadsRestoreTheCount() {
        const int before = blasThreads();
        QVERIFY(before >= 1);
        {
            const ScopedBlasThreads one(1);
            QCOMPARE(blasThreads(), 1);
        }
        QCOMPARE(blasThreads(), before);
    }
};

QTEST_GUILESS_MAIN(BlasTest)
#include "BlasTest.moc"
