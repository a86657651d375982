// The kernel route (docs/kernel-route.md): the Fourier basis's closed-form ψ(a)·ψ(b) equals
// the inner product of its features; a model fitted by the kernel route predicts what the
// feature route's minimum-norm model predicts (KNM, and KLM/KBM with the relifted rollout) to
// 1e-8; a saved kernel-route model predicts bit-identically after a JSON round trip; and the
// route is offered only where it is exact.
#include "CoreBases.h"
#include "ModelTestSystems.h"
#include "TestSupport.h"
#include "koopman/Error.h"
#include "koopman/lifting/FourierKernel.h"
#include "koopman/lifting/LiftedState.h"
#include "koopman/models/KernelKoopmanModel.h"
#include "koopman/models/KoopmanModelFactory.h"
#include "koopman/models/KoopmanNonlinearModel.h"
#include "koopman/models/LiftedKoopmanModel.h"

#include <QObject>
#include <QtTest>

using namespace koopman;

Q_DECLARE_METATYPE(koopman::KoopmanKind)

namespace {

/// y_{k+1} = 0.6 y − 0.2 y u + 0.3 sin(u) + 0.1 y² (n = m = 1), stable on the inputs' range.
Part nonlinearPart(Index samples, unsigned seed) {
    const Matrix u = kwmodels::uniform(samples, 1, -1.0, 1.0, seed);
    return kwmodels::simulatePart(
        u, Vector::Constant(1, 0.1), [](const Vector& y, const Vector& uk) {
            Vector next(1);
            next(0) = 0.6 * y(0) - 0.2 * y(0) * uk(0) + 0.3 * std::sin(uk(0)) + 0.1 * y(0) * y(0);
            return next;
        });
}

double maxRelativeDifference(const Trajectory& a, const Trajectory& b) {
    const auto rows = a.y.rows() - a.first;
    const Matrix da = a.y.bottomRows(rows), db = b.y.bottomRows(rows);
    return (da - db).cwiseAbs().maxCoeff() / db.cwiseAbs().maxCoeff();
}

std::unique_ptr<Model> featureModel(KoopmanKind kind, const ModelConfig& c) {
    const int p = koopmanBasisVariables(kind, c.outputs, c.inputs, c.delays);
    auto b = kwmodels::basis("fourier", p, c.degree());
    if (kind == KoopmanKind::Nonlinear)
        return std::make_unique<KoopmanNonlinearModel>(c, b);
    return std::make_unique<LiftedKoopmanModel>(kind, c, b);
}

std::unique_ptr<Model> kernelModel(KoopmanKind kind, const ModelConfig& c) {
    const int p = koopmanBasisVariables(kind, c.outputs, c.inputs, c.delays);
    return std::make_unique<KernelKoopmanModel>(kind, c,
                                                std::make_shared<FourierKernel>(p, c.degree()));
}

} // namespace

class KernelRouteTest : public QObject {
    Q_OBJECT
private slots:
    // Π_i (1 + Σ_j cos 2πj(a_i − b_i)) + aᵀb against F Fᵀ of the lifted features, entry by
    // entry, for points inside and outside [-1, 1] (test data leave it).
    void fourierKernelIsTheFeatureInnerProduct_data() {
        QTest::addColumn<int>("p");
        QTest::addColumn<int>("degree");
        for (int p : {1, 2, 4, 6})
            for (int degree : {1, 2, 3})
                QTest::addRow("p=%d rho=%d", p, degree) << p << degree;
    }
    void fourierKernelIsTheFeatureInnerProduct() {
        QFETCH(int, p);
        QFETCH(int, degree);
        const Matrix a = kwmodels::uniform(37, p, -1.3, 1.3, 11);
        const Matrix b = kwmodels::uniform(300, p, -1.3, 1.3, 12);
        const LiftedState lifted(kwmodels::basis("fourier", p, degree));
        const Matrix features = lifted.lift(a) * lifted.lift(b).transpose();

        const FourierKernel kernel(p, degree);
        QCOMPARE(kernel.basisSize(), std::uint64_t(lifted.basis().size()));
        Matrix pa, pb;
        kernel.prepare(a, pa);
        kernel.prepare(b, pb);
        Matrix closed(a.rows(), b.rows());
        kernel.evaluate(pa, pb, closed);
        const double scale = features.cwiseAbs().maxCoeff();
        QVERIFY2((closed - features).cwiseAbs().maxCoeff() <= 1e-12 * scale,
                 qPrintable(QString::number((closed - features).cwiseAbs().maxCoeff())));
    }

    // The same cell by both routes: the feature route's N x N (K ≥ N) or K x K (K < N) form
    // built from features, the kernel route's K x K form from the kernel. One-step
    // predictions on held-out data agree to 1e-8 (relative to the outputs); where the fit is
    // well posed (K well above the regressor count) so do the free runs and their NRMSE. (A
    // model that interpolates its data, K < N, has a chaotic free run: rounding alone moves
    // it, whichever route.)
    void kernelRouteEqualsFeatureRoute_data() {
        QTest::addColumn<KoopmanKind>("kind");
        QTest::addColumn<int>("degree");
        QTest::addColumn<int>("delays");
        QTest::addColumn<int>("samples");
        QTest::addColumn<double>("ridge");
        QTest::addColumn<bool>("freeRun");
        QTest::newRow("KNM rho=1 d=1") << KoopmanKind::Nonlinear << 1 << 1 << 400 << 0.0 << true;
        QTest::newRow("KNM rho=2 d=0") << KoopmanKind::Nonlinear << 2 << 0 << 400 << 0.0 << true;
        QTest::newRow("KNM rho=3 d=0 ridge")
            << KoopmanKind::Nonlinear << 3 << 0 << 400 << 1e-3 << true;
        QTest::newRow("KNM rho=2 d=1, K < N")
            << KoopmanKind::Nonlinear << 2 << 1 << 300 << 0.0 << false;
        QTest::newRow("KLM rho=1 d=1") << KoopmanKind::Linear << 1 << 1 << 400 << 0.0 << true;
        QTest::newRow("KLM rho=3 d=1, K < N")
            << KoopmanKind::Linear << 3 << 1 << 120 << 0.0 << false;
        QTest::newRow("KBM rho=1 d=1") << KoopmanKind::Bilinear << 1 << 1 << 300 << 0.0 << true;
        QTest::newRow("KBM rho=2 d=0") << KoopmanKind::Bilinear << 2 << 0 << 300 << 0.0 << true;
    }
    void kernelRouteEqualsFeatureRoute() {
        QFETCH(KoopmanKind, kind);
        QFETCH(int, degree);
        QFETCH(int, delays);
        QFETCH(int, samples);
        QFETCH(double, ridge);
        QFETCH(bool, freeRun);
        ModelConfig c = kwmodels::config(toString(kind), "fourier", degree, delays, 1, 1);
        c.rollout = Rollout::Relifted;
        c.ridge = ridge;
        const std::vector<Part> train{nonlinearPart(samples, 1), nonlinearPart(samples / 3, 2)};
        const Part test = nonlinearPart(250, 3);
        auto features = featureModel(kind, c);
        auto kernel = kernelModel(kind, c);
        features->fit(train);
        kernel->fit(train);
        QCOMPARE(kernel->dimensions().regressorDim, features->dimensions().regressorDim);

        const Trajectory f1 = features->predictAhead(test, 1), k1 = kernel->predictAhead(test, 1);
        QVERIFY2(maxRelativeDifference(k1, f1) <= 1e-8,
                 qPrintable(QString::number(maxRelativeDifference(k1, f1))));
        if (!freeRun)
            return;
        const Trajectory fa = features->simulate(test), ka = kernel->simulate(test);
        QVERIFY(!fa.diverged && !ka.diverged);
        QVERIFY2(maxRelativeDifference(ka, fa) <= 1e-8,
                 qPrintable(QString::number(maxRelativeDifference(ka, fa))));
        const Trajectory fh = features->predictAhead(test, 3), kh = kernel->predictAhead(test, 3);
        QVERIFY2(maxRelativeDifference(kh, fh) <= 1e-8,
                 qPrintable(QString::number(maxRelativeDifference(kh, fh))));
        const double nf = kwmodels::nrmse(test.y, fa), nk = kwmodels::nrmse(test.y, ka);
        QVERIFY2(nf < 0.2, qPrintable(QString::number(nf))); // a model worth comparing
        QVERIFY2(std::abs(nk - nf) <= 1e-8 * nf, qPrintable(QString::number(nk - nf)));
    }

    // A saved kernel-route model holds the K training points and the K x n weights; the
    // factory rebuilds it from the JSON text and it predicts the same bits.
    void savedModelPredictsTheSame() {
        for (KoopmanKind kind : {KoopmanKind::Nonlinear, KoopmanKind::Bilinear}) {
            ModelConfig c = kwmodels::config(toString(kind), "fourier", 2, 1, 1, 1);
            c.rollout = Rollout::Relifted;
            auto model = kernelModel(kind, c);
            model->fit({nonlinearPart(150, 4)});
            const nlohmann::json saved = nlohmann::json::parse(model->toJson().dump());
            QCOMPARE(saved["route"].get<std::string>(), std::string("kernel"));
            QCOMPARE(saved["points"]["rows"].get<int>(), 148);
            QCOMPARE(saved["weights"]["cols"].get<int>(), 1);
            QVERIFY(!saved["basis"].contains("sin")); // no feature is listed, whatever N_h

            const KoopmanModelFactory<> factory(kind);
            const auto loaded = factory.load(saved, kwtest::core_bases::find("fourier"));
            const Part test = nonlinearPart(120, 5);
            const Trajectory a = model->simulate(test), b = loaded->simulate(test);
            QVERIFY(a.y == b.y);
            QCOMPARE(loaded->config().rollout, Rollout::Relifted);
        }
    }

    // Offered only where it is exact: the Fourier basis, and for KLM/KBM the relifted rollout
    // (the lifted one needs every row of A). A saved model naming a basis without a kernel
    // is an error that says so.
    void routeOnlyWhereExact() {
        const auto* fourier = kwtest::core_bases::find("fourier");
        const auto* monomial = kwtest::core_bases::find("monomial");
        ModelConfig c = kwmodels::config("linear", "fourier", 2, 1, 1, 1);
        const KoopmanModelFactory<> linear(KoopmanKind::Linear);
        QVERIFY(!linear.kernelRouteEstimate(c, fourier, 100, 100));
        QVERIFY_THROWS_EXCEPTION(InputError, linear.createKernelRoute(c, fourier));
        QVERIFY_THROWS_EXCEPTION(InputError, kernelModel(KoopmanKind::Linear, c));
        c.rollout = Rollout::Relifted;
        QVERIFY(linear.kernelRouteEstimate(c, fourier, 100, 100));
        QVERIFY(!linear.kernelRouteEstimate(c, monomial, 100, 100));

        ModelConfig knm = kwmodels::config("nonlinear", "fourier", 2, 1, 1, 1);
        const KoopmanModelFactory<> nonlinear(KoopmanKind::Nonlinear);
        const auto estimate = nonlinear.kernelRouteEstimate(knm, fourier, 1000, 1000);
        QVERIFY(estimate);
        QVERIFY(estimate->bytes >= 3.0 * 8.0 * 1000.0 * 1000.0); // K², its copy, eigenvectors
        QVERIFY(estimate->breakdown.find("kernel route") != std::string::npos);

        auto model = kernelModel(KoopmanKind::Nonlinear, knm);
        model->fit({nonlinearPart(60, 6)});
        nlohmann::json saved = model->toJson();
        saved["basis"]["id"] = "monomial";
        QVERIFY_THROWS_EXCEPTION(InputError, nonlinear.load(saved, monomial));
    }
};

QTEST_GUILESS_MAIN(KernelRouteTest)
#include "KernelRouteTest.moc"
