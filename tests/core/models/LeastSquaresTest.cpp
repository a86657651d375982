// The least squares of METHOD.md §6 against closed forms: ridge by Cholesky, the minimum-norm
// solution where columns repeat, the K x K form against the N x N form, and cancellation.
#include "ModelTestSystems.h"
#include "TestSupport.h"
#include "koopman/Error.h"
#include "koopman/models/GramAccumulator.h"
#include "koopman/models/GramShare.h"
#include "koopman/models/MinNormSolver.h"

#include <QObject>
#include <QtTest>

#include <atomic>
#include <memory>
#include <thread>

using namespace koopman;

namespace {

/// A regression held in memory: the simplest RegressionProblem, to test the solver alone.
class DenseProblem : public RegressionProblem {
public:
    DenseProblem(Matrix r, Matrix t) : r_(std::move(r)), t_(std::move(t)) {}
    Index rows() const override { return r_.rows(); }
    Index regressorDim() const override { return r_.cols(); }
    Index targetDim() const override { return t_.cols(); }
    void regressorBlock(Index first, Index count, Matrix& out) const override {
        out = r_.middleRows(first, count);
    }
    void targetBlock(Index first, Index count, Matrix& out) const override {
        out = t_.middleRows(first, count);
    }

private:
    Matrix r_;
    Matrix t_;
};

Matrix fitWith(const RegressionProblem& p, LeastSquaresForm form, double ridge, Index block) {
    LeastSquaresOptions o;
    o.form = form;
    o.ridge = ridge;
    o.blockRows = block;
    return fitLeastSquares(p, o);
}

} // namespace

class LeastSquaresTest : public QObject {
    Q_OBJECT
private slots:
    void ridgeMatchesClosedForm_data() {
        QTest::addColumn<int>("form");
        QTest::addColumn<int>("block");
        QTest::newRow("gram, one block") << int(LeastSquaresForm::Gram) << 512;
        QTest::newRow("gram, blocks of 2") << int(LeastSquaresForm::Gram) << 2;
        QTest::newRow("kernel, one block") << int(LeastSquaresForm::Kernel) << 512;
        QTest::newRow("kernel, blocks of 1") << int(LeastSquaresForm::Kernel) << 1;
    }
    // R = [1 0; 0 1; 1 1], t = [1 2 3], λ = 1/2: (RᵀR + λI)⁻¹ Rᵀt = [20/21, 34/21] by hand.
    void ridgeMatchesClosedForm() {
        QFETCH(int, form);
        QFETCH(int, block);
        Matrix r(3, 2);
        r << 1, 0, 0, 1, 1, 1;
        Matrix t(3, 1);
        t << 1, 2, 3;
        const Matrix w = fitWith(DenseProblem(r, t), LeastSquaresForm(form), 0.5, block);
        QCOMPARE(w.rows(), 1);
        QCOMPARE(w.cols(), 2);
        KW_EXPECT_NEAR(w(0, 0), 20.0 / 21.0, 1e-14);
        KW_EXPECT_NEAR(w(0, 1), 34.0 / 21.0, 1e-14);
    }

    void minimumNormSplitsRepeatedColumns_data() {
        QTest::addColumn<int>("form");
        QTest::newRow("gram") << int(LeastSquaresForm::Gram);
        QTest::newRow("kernel") << int(LeastSquaresForm::Kernel);
    }
    // Two equal columns: every w with w1 + w2 = 2 fits t = 2r exactly; the minimum-norm one is
    // w1 = w2 = 1 (the truncated eigenvalue is discarded, not inverted).
    void minimumNormSplitsRepeatedColumns() {
        QFETCH(int, form);
        Matrix r(4, 2);
        r << 1, 1, 2, 2, 3, 3, -1, -1;
        const Matrix t = 2.0 * r.col(0);
        const Matrix w = fitWith(DenseProblem(r, t), LeastSquaresForm(form), 0.0, 3);
        KW_EXPECT_NEAR(w(0, 0), 1.0, 1e-12);
        KW_EXPECT_NEAR(w(0, 1), 1.0, 1e-12);
    }

    // A wide problem (more columns than rows): both forms give the same minimum-norm W, and it
    // interpolates the targets.
    void kernelFormEqualsGramFormWhenWide() {
        const Matrix r = kwmodels::uniform(12, 30, -1, 1, 3);
        const Matrix t = kwmodels::uniform(12, 2, -1, 1, 4);
        const DenseProblem p(r, t);
        QCOMPARE(resolvedForm(LeastSquaresForm::Automatic, 30, 12), LeastSquaresForm::Kernel);
        const Matrix gram = fitWith(p, LeastSquaresForm::Gram, 0.0, 5);
        const Matrix kernel = fitWith(p, LeastSquaresForm::Kernel, 0.0, 5);
        QVERIFY((gram - kernel).norm() <= 1e-9 * kernel.norm());
        QVERIFY((r * kernel.transpose() - t).norm() <= 1e-10 * t.norm());
    }

    void kernelFormEqualsGramFormWhenTall() {
        const Matrix r = kwmodels::uniform(40, 6, -1, 1, 5);
        const Matrix t = kwmodels::uniform(40, 3, -1, 1, 6);
        const DenseProblem p(r, t);
        QCOMPARE(resolvedForm(LeastSquaresForm::Automatic, 6, 40), LeastSquaresForm::Gram);
        const Matrix gram = fitWith(p, LeastSquaresForm::Gram, 0.0, 7);
        const Matrix kernel = fitWith(p, LeastSquaresForm::Kernel, 0.0, 7);
        const Matrix direct = r.colPivHouseholderQr().solve(t).transpose();
        QVERIFY((gram - direct).norm() <= 1e-12 * direct.norm());
        QVERIFY((kernel - direct).norm() <= 1e-10 * direct.norm());
    }

    void rankUpdateAndGemmAgree() {
        const Matrix r = kwmodels::uniform(50, 8, -1, 1, 8);
        const Matrix t = kwmodels::uniform(50, 2, -1, 1, 9);
        GramAccumulator syrk(8, 2, GramUpdate::RankUpdate);
        GramAccumulator gemm(8, 2, GramUpdate::Gemm);
        for (Index first = 0; first < 50; first += 16) {
            const Index n = std::min<Index>(16, 50 - first);
            syrk.add(r.middleRows(first, n), t.middleRows(first, n));
            gemm.add(r.middleRows(first, n), t.middleRows(first, n));
        }
        QCOMPARE(syrk.rows(), 50);
        const Matrix exact = r.transpose() * r;
        QVERIFY((syrk.gram() - exact).norm() <= 1e-13 * exact.norm());
        QVERIFY((gemm.gram() - exact).norm() <= 1e-13 * exact.norm());
        QVERIFY((syrk.cross() - r.transpose() * t).norm() <= 1e-13 * syrk.cross().norm());
    }

    // Two fits of one key side by side: the first to ask streams, the second waits for its
    // store and takes it (no Gram streamed twice: a sweep's count of shared Grams does not
    // depend on which fits ran at once); after an abandon the waiting fit streams instead.
    void aTwinWaitsForTheStreamingFit() {
        for (bool stores : {true, false}) {
            GramShare share;
            share.expect("k", 2);
            const auto any = [](const SharedGram&) { return true; };
            bool first = false;
            QVERIFY(!share.take("k", any, &first));
            QVERIFY(first);
            std::atomic<bool> took{false};
            bool second = true;
            std::shared_ptr<const SharedGram> got;
            std::thread twin([&] {
                got = share.take("k", any, &second);
                took = true;
            });
            QTest::qWait(100);
            QVERIFY(!took); // waiting for the first fit's Gram
            if (stores)
                share.store("k", std::make_shared<SharedGram>());
            else
                share.abandon("k");
            twin.join();
            QCOMPARE(bool(got), stores);
            QCOMPARE(second, !stores); // abandoned: the twin streams it itself
            QCOMPARE(share.reused(), stores ? 1 : 0);
        }
    }

    // Fits of one problem at several λ in a GramShareScope stream the Gram once and give the
    // bits, diagnostics included, of fits that stream their own; the share keeps the Gram
    // for as many fits as announced, and never hands it to another problem's fit.
    void fitsOfOneProblemShareItsGram() {
        Matrix r = Matrix::Random(300, 12);
        r.col(11) = r.col(3); // a dependent column, so the diagnostics have something to say
        const Matrix t = Matrix::Random(300, 2);
        const DenseProblem p(r, t);
        const auto fit = [&p](double ridge, RegressionDiagnostics& d) {
            LeastSquaresOptions o;
            o.form = LeastSquaresForm::Gram;
            o.ridge = ridge;
            o.blockRows = 64;
            o.diagnostics = &d;
            return fitLeastSquares(p, o);
        };
        const std::vector<double> ridges{0.0, 1e-3, 1.0};
        GramShare share;
        share.expect("cell", int(ridges.size()));
        for (const double ridge : ridges) {
            RegressionDiagnostics alone;
            RegressionDiagnostics shared;
            const Matrix own = fit(ridge, alone);
            const GramShareScope scope(&share, "cell");
            const Matrix w = fit(ridge, shared);
            QVERIFY(w == own); // bit for bit
            QCOMPARE(shared.rank, alone.rank);
            QCOMPARE(shared.largestEigenvalue, alone.largestEigenvalue);
            QCOMPARE(shared.smallestKeptEigenvalue, alone.smallestKeptEigenvalue);
            QCOMPARE(shared.dependentColumns, alone.dependentColumns);
        }
        QCOMPARE(share.stored(), 1);
        QCOMPARE(share.reused(), 2);
        // All three announced fits took it: the share holds it no longer.
        {
            const GramShareScope scope(&share, "cell");
            RegressionDiagnostics d;
            (void)fit(0.5, d);
        }
        QCOMPARE(share.stored(), 1);
        QCOMPARE(share.reused(), 2);
        // Another problem under a key that holds a Gram streams its own.
        share.expect("other", 2);
        {
            const GramShareScope scope(&share, "other");
            RegressionDiagnostics d;
            (void)fit(0.0, d);
        }
        const DenseProblem narrower(r.leftCols(5), t);
        LeastSquaresOptions o;
        o.form = LeastSquaresForm::Gram;
        Matrix w;
        {
            const GramShareScope scope(&share, "other");
            w = fitLeastSquares(narrower, o);
        }
        QVERIFY(w == fitLeastSquares(narrower, o));
        QCOMPARE(share.reused(), 2);
    }

    void cancelStopsBetweenBlocks() {
        const DenseProblem p(kwmodels::uniform(20, 3, -1, 1, 1), kwmodels::uniform(20, 1, -1, 1, 2));
        std::atomic<bool> cancel{true};
        LeastSquaresOptions o;
        o.cancel = &cancel;
        QVERIFY_THROWS_EXCEPTION(CancelledError, (void)fitLeastSquares(p, o));
        o.form = LeastSquaresForm::Kernel;
        QVERIFY_THROWS_EXCEPTION(CancelledError, (void)fitLeastSquares(p, o));
    }

    void emptyAndBadInputAreErrors() {
        const DenseProblem empty(Matrix(0, 3), Matrix(0, 1));
        QVERIFY_THROWS_EXCEPTION(InputError, (void)fitLeastSquares(empty));
        Matrix g = Matrix::Identity(2, 2);
        g(1, 1) = std::numeric_limits<double>::infinity();
        QVERIFY_THROWS_EXCEPTION(NumericalError, (void)solveGram(g, Matrix::Ones(2, 1), 0.0));
        QVERIFY_THROWS_EXCEPTION(InputError,
                                 (void)solveGram(Matrix::Identity(2, 2), Matrix::Ones(2, 1), -1.0));
    }
};

QTEST_GUILESS_MAIN(LeastSquaresTest)
#include "LeastSquaresTest.moc"
