// Dimensions and cost known before building (the memory guard's input): the conformance
// vectors' dimensions, what a built model reports, and a finite estimate for huge bases.
#include "ModelTestSystems.h"
#include "TestSupport.h"
#include "CoreBases.h"
#include "koopman/lifting/Dimensions.h"
#include "koopman/models/LiftedKoopmanModel.h"
#include "koopman/models/ModelSizing.h"

#include <QObject>
#include <QtTest>

#include <cmath>

using namespace koopman;

namespace {

ModelDimensions dimsFor(KoopmanKind kind, const std::string& basisId, int degree, int delays,
                        int n, int m) {
    const ModelConfig c = kwmodels::config(toString(kind), basisId, degree, delays, n, m);
    const int p = koopmanBasisVariables(kind, n, m, delays);
    return koopmanDimensions(kind, c, kwtest::core_bases::dimension(basisId, p, c.basisParams),
                             kwtest::core_bases::containsLinearTerms(basisId));
}

} // namespace

class ModelSizingTest : public QObject {
    Q_OBJECT
private slots:
    // tests/data/conformance/expected.json: n = 1, m = 2, d = 1 (q = 4).
    void conformanceDimensions_data() {
        QTest::addColumn<int>("kind");
        QTest::addColumn<QString>("basis");
        QTest::addColumn<int>("degree");
        QTest::addColumn<int>("delays");
        QTest::addColumn<qulonglong>("basisDim");
        QTest::addColumn<qulonglong>("liftedDim");
        QTest::addColumn<qulonglong>("regressorDim");
        const int L = int(KoopmanKind::Linear), B = int(KoopmanKind::Bilinear),
                  N = int(KoopmanKind::Nonlinear);
        QTest::newRow("monomial linear") << L << "monomial" << 2 << 1 << 14ull << 15ull << 17ull;
        QTest::newRow("monomial bilinear") << B << "monomial" << 2 << 1 << 14ull << 15ull << 45ull;
        QTest::newRow("monomial nonlinear") << N << "monomial" << 2 << 1 << 27ull << 28ull << 28ull;
        QTest::newRow("gaussian bilinear") << B << "gaussian" << 2 << 1 << 2ull << 7ull << 21ull;
        QTest::newRow("gaussian nonlinear") << N << "gaussian" << 2 << 1 << 2ull << 9ull << 9ull;
        QTest::newRow("fourier bilinear") << B << "fourier" << 2 << 1 << 624ull << 629ull << 1887ull;
        QTest::newRow("fourier nonlinear") << N << "fourier" << 2 << 1 << 15624ull << 15631ull
                                           << 15631ull;
        QTest::newRow("sparse-fourier linear") << L << "sparse-fourier" << 2 << 1 << 44ull << 49ull
                                               << 51ull;
        QTest::newRow("monomial nonlinear d=2") << N << "monomial" << 3 << 2 << 219ull << 220ull
                                                << 220ull;
    }
    void conformanceDimensions() {
        QFETCH(int, kind);
        QFETCH(QString, basis);
        QFETCH(int, degree);
        QFETCH(int, delays);
        QFETCH(qulonglong, basisDim);
        QFETCH(qulonglong, liftedDim);
        QFETCH(qulonglong, regressorDim);
        const auto d = dimsFor(KoopmanKind(kind), basis.toStdString(), degree, delays, 1, 2);
        QCOMPARE(qulonglong(*d.basisDim), basisDim);
        QCOMPARE(qulonglong(*d.liftedDim), liftedDim);
        QCOMPARE(qulonglong(d.regressorDim), regressorDim);
    }

    // What a built model reports equals the closed form, target rows included.
    void builtModelAgreesWithClosedForm() {
        const ModelConfig c = kwmodels::config("bilinear", "monomial", 2, 2, 2, 1);
        LiftedKoopmanModel model(KoopmanKind::Bilinear, c, kwmodels::basis("monomial", 8, 2));
        const auto built = model.dimensions();
        const auto closed = dimsFor(KoopmanKind::Bilinear, "monomial", 2, 2, 2, 1);
        QCOMPARE(built.regressorDim, closed.regressorDim);
        QCOMPARE(*built.liftedDim, *closed.liftedDim);
        // Fitted rows: the 2 outputs and the 36 degree-2 terms of h̃ (N_h = 44, minus p = 8).
        QCOMPARE(built.targetDim, std::uint64_t(2 + 36));
        QCOMPARE(closed.targetDim, built.targetDim);
    }

    // p = 10 Fourier of degree 2: 5^10 − 1 = 9,765,624 functions. The estimate is huge and
    // finite, in the K x K form; a saturated dimension is still finite.
    void hugeBasesGiveFiniteEstimates() {
        const auto d = dimsFor(KoopmanKind::Nonlinear, "fourier", 2, 1, 2, 3); // p = 7 + 3
        QCOMPARE(*d.basisDim, std::uint64_t(9765624));
        const ModelConfig c = kwmodels::config("nonlinear", "fourier", 2, 1, 2, 3);
        const auto e = koopmanEstimate(KoopmanKind::Nonlinear, c, d, 10000, 20000);
        QVERIFY(std::isfinite(e.bytes) && std::isfinite(e.flops));
        QVERIFY(e.bytes > 8.0 * 10000.0 * 10000.0); // at least the K x K kernel
        QVERIFY(e.breakdown.find("kernel form") != std::string::npos);

        ModelDimensions saturated = d;
        saturated.basisDim = dims::saturated;
        saturated.liftedDim = dims::saturated;
        saturated.regressorDim = dims::saturated;
        saturated.targetDim = dims::saturated;
        const auto s = koopmanEstimate(KoopmanKind::Bilinear, c, saturated, 10000, 20000);
        QVERIFY(std::isfinite(s.bytes) && std::isfinite(s.flops) && s.bytes > 1e30);
        const auto sat = koopmanDimensions(KoopmanKind::Bilinear, c, dims::saturated, false);
        QCOMPARE(sat.regressorDim, dims::saturated);
    }

    // The Gram form costs N² doubles plus twice that for the eigensolver: 15 + 2 inputs = 17
    // columns on 998 pairs.
    void gramFormEstimateCountsTheGram() {
        const auto d = dimsFor(KoopmanKind::Linear, "monomial", 2, 1, 1, 2);
        const ModelConfig c = kwmodels::config("linear", "monomial", 2, 1, 1, 2);
        const auto e = koopmanEstimate(KoopmanKind::Linear, c, d, 998, 1000);
        QVERIFY(e.breakdown.find("Gram form") != std::string::npos);
        QVERIFY(e.bytes >= 8.0 * 3.0 * 17.0 * 17.0);
        QVERIFY(e.bytes < 8.0 * 1e5);
        QVERIFY(e.flops >= 998.0 * 17.0 * 17.0);
    }
};

QTEST_GUILESS_MAIN(ModelSizingTest)
#include "ModelSizingTest.moc"
