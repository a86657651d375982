// What the least squares reports about its regressor (RegressionDiagnostics.h) against closed
// forms: the rank, the condition number of the Gram's kept eigenvalues, a duplicated column
// named as the later copy, constant columns, and the ridge-shifted condition number, in both
// the N x N and the K x K form.
#include "koopman/models/RegressionDiagnostics.h"
#include "TestSupport.h"
#include "koopman/models/MinNormSolver.h"

#include <QObject>
#include <QtTest>

using namespace koopman;

namespace {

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

RegressionDiagnostics diagnose(const Matrix& r, LeastSquaresForm form, double ridge = 0.0,
                               Index intercept = -1, Index block = 2) {
    const DenseProblem problem(r, Matrix::Ones(r.rows(), 1));
    RegressionDiagnostics d;
    LeastSquaresOptions o;
    o.form = form;
    o.ridge = ridge;
    o.blockRows = block;
    o.diagnostics = &d;
    o.interceptColumn = intercept;
    (void)fitLeastSquares(problem, o);
    return d;
}

/// Columns 3·e1, e2 and again 3·e1 over four rows: the Gram's eigenvalues are 18, 1 and 0.
Matrix duplicatedColumn() {
    Matrix r = Matrix::Zero(4, 3);
    r(0, 0) = 3.0;
    r(1, 1) = 1.0;
    r(0, 2) = 3.0;
    return r;
}

} // namespace

class RegressionDiagnosticsTest : public QObject {
    Q_OBJECT
private slots:
    void aDuplicatedColumnCostsOneRank_data() {
        QTest::addColumn<int>("form");
        QTest::newRow("gram") << int(LeastSquaresForm::Gram);
        QTest::newRow("kernel") << int(LeastSquaresForm::Kernel);
    }
    void aDuplicatedColumnCostsOneRank() {
        QFETCH(int, form);
        const auto d = diagnose(duplicatedColumn(), LeastSquaresForm(form));
        QCOMPARE(d.rows, Index(4));
        QCOMPARE(d.columns, Index(3));
        QCOMPARE(d.rank, Index(2));
        QCOMPARE(d.collinearCount(), Index(1));
        KW_EXPECT_NEAR(d.largestEigenvalue, 18.0, 1e-12);
        KW_EXPECT_NEAR(d.smallestKeptEigenvalue, 1.0, 1e-12);
        KW_EXPECT_NEAR(d.conditionNumber(), 18.0, 1e-11);
        QCOMPARE(d.dependentColumns, std::vector<Index>{2}); // the later copy
        QCOMPARE(d.constantCount, Index(0));                 // columns with zeros vary
        QCOMPARE(d.kernelForm, LeastSquaresForm(form) == LeastSquaresForm::Kernel);
    }

    // x = 1 … 4, a column of 2s and the intercept: the 2s are constant, and the intercept (after
    // them) is their multiple, so the in-order scan names the intercept as dependent.
    void aConstantColumnIsNamedAndTheInterceptIsNot() {
        Matrix r(4, 3);
        r << 1, 2, 1, 2, 2, 1, 3, 2, 1, 4, 2, 1;
        const auto d = diagnose(r, LeastSquaresForm::Gram, 0.0, /*intercept=*/2);
        QCOMPARE(d.constantCount, Index(1));
        QCOMPARE(d.constantColumns, std::vector<Index>{1});
        QCOMPARE(d.rank, Index(2));
        QCOMPARE(d.dependentColumns, std::vector<Index>{2});
    }

    // Orthogonal columns of norms 3 and 1: eigenvalues 9 and 1; with λ = 1 the solve faces
    // (9 + 1) / (1 + 1) = 5.
    void ridgeReportsBothConditionNumbers() {
        Matrix r = Matrix::Zero(3, 2);
        r(0, 0) = 3.0;
        r(1, 1) = 1.0;
        const auto d = diagnose(r, LeastSquaresForm::Gram, 1.0);
        QCOMPARE(d.rank, Index(2));
        KW_EXPECT_NEAR(d.conditionNumber(), 9.0, 1e-12);
        KW_EXPECT_NEAR(d.regularizedConditionNumber(), 5.0, 1e-12);
        QVERIFY(d.dependentColumns.empty());
    }

    // Fewer rows than columns (the K x K form): the rank is the row count's at most, and the
    // first dependent columns are named from the leading columns alone.
    void aWideRegressorNamesItsFirstDependentColumns() {
        Matrix r(3, 8);
        for (Index j = 0; j < 8; ++j)
            for (Index k = 0; k < 3; ++k)
                r(k, j) = std::pow(double(k + 1), double(j)); // Vandermonde: any 3 independent
        const auto d = diagnose(r, LeastSquaresForm::Automatic);
        QVERIFY(d.kernelForm);
        QCOMPARE(d.rank, Index(3));
        QCOMPARE(d.collinearCount(), Index(5));
        QCOMPARE(d.dependentColumns, (std::vector<Index>{3, 4, 5, 6, 7}));
    }

    void theScanStopsAtItsLimit() {
        Matrix g = Matrix::Ones(6, 6); // six copies of one column
        QCOMPARE(dependentColumns(g, 1e-14 * 6.0, 2), (std::vector<Index>{1, 2}));
        QVERIFY(dependentColumns(Matrix::Identity(4, 4), 1e-14, 5).empty());
    }
};

QTEST_GUILESS_MAIN(RegressionDiagnosticsTest)
#include "RegressionDiagnosticsTest.moc"
