// The one guard (FitGuard.h): for a table of setups (fits, refusals by memory and by time,
// with and without a shared budget) the verdict of assessFit is the status runFit reaches,
// with the same reason and estimate; and the sizes are counted in snapshot pairs, as the
// fit uses them.
#include "PluginFixture.h"

#include "koopman/Error.h"
#include "koopman/data/Part.h"
#include "koopman/evaluation/FitGuard.h"
#include "koopman/evaluation/MemoryBudget.h"

#include <QtTest>

#include <memory>

using koopman::FitRequest;
using koopman::FitStatus;
using koopman::GuardDecision;

Q_DECLARE_METATYPE(GuardDecision)

namespace {

FitRequest request(const std::string& basis, const std::string& model, int degree) {
    FitRequest r;
    r.config.model = model;
    r.config.basis = basis;
    if (!basis.empty())
        r.config.basisParams = {{"degree", degree}};
    return r;
}

} // namespace

class FitGuardTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kwtest::PluginFixture> plugins_;
    koopman::Session session_;

private slots:
    void initTestCase() {
        plugins_ = std::make_unique<kwtest::PluginFixture>();
        if (!plugins_->has("monomial", "linear") || !plugins_->has("fourier", "nonlinear") ||
            !plugins_->has("gaussian", "bilinear") || !plugins_->has("", "ssm"))
            QSKIP("the plugins are not built");
        session_ = kwtest::conformanceSession();
    }

    void sizesCountSnapshotPairs() {
        for (int d : {0, 1, 3}) {
            FitRequest r = request("monomial", "linear", 2);
            r.config.delays = d;
            r.horizon = 2;
            const koopman::FitSizes sizes = koopman::fitSizes(session_, r);
            std::uint64_t pairs = 0, samples = 0;
            for (const koopman::Part& p : koopman::partsOf(session_, koopman::PartRole::Train)) {
                pairs += std::uint64_t(std::max<koopman::Index>(p.samples() - d - 1, 0));
                samples += std::uint64_t(p.samples());
            }
            for (const koopman::Part& p : koopman::partsOf(session_, koopman::PartRole::Test))
                samples += std::uint64_t(p.samples());
            QCOMPARE(sizes.trainingPairs, pairs);
            QCOMPARE(sizes.evaluatedSamples, samples * 3);
            QCOMPARE(sizes.inputs, session_.inputCount());
            QCOMPARE(sizes.outputs, session_.outputCount());
        }
    }

    void verdictIsWhatTheFitDoes_data() {
        QTest::addColumn<QString>("basis");
        QTest::addColumn<QString>("model");
        QTest::addColumn<int>("degree");
        QTest::addColumn<int>("delays");
        QTest::addColumn<double>("maxMemory");    // the request's limit; 0: the machine's
        QTest::addColumn<double>("maxSeconds");   // 0: no limit
        QTest::addColumn<double>("sharedBudget"); // a sweep's budget; 0: none
        QTest::addColumn<GuardDecision>("expected");
        const GuardDecision fit = GuardDecision::Fit, memory = GuardDecision::RefusedMemory,
                            time = GuardDecision::RefusedTime;
        QTest::newRow("small fit") << "monomial"
                                   << "linear" << 2 << 1 << 0.0 << 600.0 << 0.0 << fit;
        QTest::newRow("over the request's memory")
            << "monomial"
            << "linear" << 2 << 1 << 1024.0 << 600.0 << 0.0 << memory;
        QTest::newRow("over the time limit") << "fourier"
                                             << "nonlinear" << 1 << 1 << 0.0 << 0.01 << 0.0 << time;
        QTest::newRow("no time limit") << "gaussian"
                                       << "bilinear" << 3 << 2 << 0.0 << 0.0 << 0.0 << fit;
        QTest::newRow("beyond any machine") << "monomial"
                                            << "linear" << 12 << 12 << 0.0 << 0.0 << 0.0 << memory;
        QTest::newRow("ssm") << ""
                             << "ssm" << 0 << 1 << 0.0 << 600.0 << 0.0 << fit;
        QTest::newRow("ssm over memory") << ""
                                         << "ssm" << 0 << 1 << 4096.0 << 600.0 << 0.0 << memory;
        QTest::newRow("over a shared budget")
            << "monomial"
            << "linear" << 2 << 1 << 0.0 << 600.0 << 2048.0 << memory;
        QTest::newRow("over the request's cap inside a shared budget")
            << "monomial"
            << "linear" << 2 << 1 << 2048.0 << 600.0 << 1e12 << memory;
        QTest::newRow("inside a shared budget")
            << "hermite"
            << "nonlinear" << 2 << 1 << 0.0 << 600.0 << 1e12 << fit;
    }
    void verdictIsWhatTheFitDoes() {
        QFETCH(QString, basis);
        QFETCH(QString, model);
        QFETCH(int, degree);
        QFETCH(int, delays);
        QFETCH(double, maxMemory);
        QFETCH(double, maxSeconds);
        QFETCH(double, sharedBudget);
        QFETCH(GuardDecision, expected);
        FitRequest r = request(basis.toStdString(), model.toStdString(), degree);
        r.config.delays = delays;
        r.maxMemoryBytes = maxMemory;
        r.maxSeconds = maxSeconds;
        std::unique_ptr<koopman::MemoryBudget> budget;
        if (sharedBudget > 0.0)
            budget = std::make_unique<koopman::MemoryBudget>(sharedBudget, "the sweep's budget");

        const koopman::GuardVerdict verdict =
            koopman::assessFit(session_, r, plugins_->lookup(), budget.get());
        const koopman::FitOutcome outcome =
            koopman::runFit(session_, r, plugins_->lookup(), budget.get());

        QCOMPARE(verdict.decision, expected);
        QCOMPARE(verdict.refused(), outcome.status == FitStatus::Refused);
        QCOMPARE(QString::fromStdString(verdict.reason), QString::fromStdString(outcome.reason));
        QCOMPARE(verdict.estimate.bytes, outcome.estimate.bytes);
        QCOMPARE(verdict.estimate.flops, outcome.estimate.flops);
        QCOMPARE(verdict.dims.basisDim, outcome.dims.basisDim);
        QCOMPARE(verdict.dims.liftedDim, outcome.dims.liftedDim);
        if (verdict.refused()) {
            QVERIFY(!verdict.reason.empty());
            QVERIFY2(verdict.reason.find("--") == std::string::npos, verdict.reason.c_str());
        } else {
            QVERIFY(outcome.model != nullptr);
        }
    }

    // Where the feature route is refused and the basis has a closed-form kernel, the guard
    // takes the kernel route (docs/kernel-route.md): the Fourier KNM at ρ = 2, d = 1 (N = 15 631
    // columns for 998 pairs) under a memory limit its feature blocks exceed. It computes the
    // feature route's solution: one-step NRMSE equal to 1e-8, free-run to 1e-6 (a ridge of 0.1 keeps the
    // free run out of the chaos of an interpolating fit). Below the kernel route's own need
    // the refusal names both routes.
    void kernelRouteWhereTheFeaturesAreRefused() {
        FitRequest r = request("fourier", "nonlinear", 2);
        r.config.ridge = 0.1;
        r.horizon = 1;
        const koopman::FitOutcome features = koopman::runFit(session_, r, plugins_->lookup());
        QCOMPARE(features.route, koopman::FitRoute::Features);
        QCOMPARE(features.toJson()["route"].get<std::string>(), std::string("features"));
        QVERIFY(features.model != nullptr);

        r.maxMemoryBytes = 64.0 * 1024 * 1024;
        const koopman::GuardVerdict verdict = koopman::assessFit(session_, r, plugins_->lookup());
        QCOMPARE(verdict.decision, GuardDecision::Fit);
        QCOMPARE(verdict.route, koopman::FitRoute::Kernel);
        const koopman::FitOutcome kernel = koopman::runFit(session_, r, plugins_->lookup());
        QCOMPARE(kernel.route, koopman::FitRoute::Kernel);
        QCOMPARE(kernel.status, features.status);
        QCOMPARE(kernel.toJson()["route"].get<std::string>(), std::string("kernel"));
        QCOMPARE(kernel.dims.liftedDim, features.dims.liftedDim);
        QVERIFY(kernel.estimate.breakdown.find("kernel route") != std::string::npos);
        // One-step NRMSE to 1e-8; the free run, which feeds back its own rounding over ~1000
        // steps, to 1e-6 (seen: 3e-8).
        const auto near = [](const std::optional<double>& a, const std::optional<double>& b,
                             double tol) {
            QVERIFY(a && b);
            QVERIFY2(kwtest::nearRelative(*a, *b, tol),
                     qPrintable(QString("%1 vs %2").arg(*a, 0, 'g', 17).arg(*b, 0, 'g', 17)));
        };
        near(kernel.trainAhead->nrmse, features.trainAhead->nrmse, 1e-8);
        near(kernel.testAhead->nrmse, features.testAhead->nrmse, 1e-8);
        near(kernel.train.nrmse, features.train.nrmse, 1e-6);
        near(kernel.test.nrmse, features.test.nrmse, 1e-6);

        r.maxMemoryBytes = 4.0 * 1024 * 1024;
        const koopman::FitOutcome refused = koopman::runFit(session_, r, plugins_->lookup());
        QCOMPARE(refused.status, FitStatus::Refused);
        QCOMPARE(refused.route, koopman::FitRoute::Features);
        QVERIFY2(refused.reason.find("the kernel route is refused too") != std::string::npos,
                 refused.reason.c_str());
    }

    void aBadParameterIsTheSameErrorForBoth() {
        FitRequest r = request("monomial", "linear", 20); // the metadata allows 1…12
        QString guard, fit;
        try {
            (void)koopman::assessFit(session_, r, plugins_->lookup());
        } catch (const koopman::InputError& e) {
            guard = QString::fromUtf8(e.what());
        }
        try {
            (void)koopman::runFit(session_, r, plugins_->lookup());
        } catch (const koopman::InputError& e) {
            fit = QString::fromUtf8(e.what());
        }
        QCOMPARE(guard, QStringLiteral("degree (ρ): expected an integer in 1…12, got 20"));
        QCOMPARE(fit, guard);
    }

    void theTimeVerdictFollowsTheRequestsRate() {
        FitRequest r = request("fourier", "nonlinear", 1);
        const koopman::GuardVerdict nominal = koopman::assessFit(session_, r, plugins_->lookup());
        QCOMPARE(nominal.seconds, nominal.estimate.flops / koopman::kNominalFlopsPerSecond);
        // A limit between the two estimates: refused at the nominal rate, not at a measured
        // rate a thousand times higher.
        r.maxSeconds = nominal.seconds / 10.0;
        const koopman::GuardVerdict slow = koopman::assessFit(session_, r, plugins_->lookup());
        QCOMPARE(slow.decision, GuardDecision::RefusedTime);
        QVERIFY2(slow.reason.find("at the nominal 2 GFLOP/s") != std::string::npos,
                 slow.reason.c_str());
        r.rate = {1000.0 * koopman::kNominalFlopsPerSecond, "measured"};
        const koopman::GuardVerdict fast = koopman::assessFit(session_, r, plugins_->lookup());
        QCOMPARE(fast.decision, GuardDecision::Fit);
        QCOMPARE(fast.seconds, nominal.seconds / 1000.0);
        const koopman::FitOutcome outcome = koopman::runFit(session_, r, plugins_->lookup());
        QCOMPARE(outcome.status == FitStatus::Refused, false);
        QCOMPARE(outcome.toJson()["estimate"]["flops_per_second"].get<double>(), 2e12);
        QCOMPARE(outcome.toJson()["estimate"]["rate_source"].get<std::string>(),
                 std::string("measured"));
        r.rate.flopsPerSecond = 0.5 * koopman::kNominalFlopsPerSecond; // slower than nominal
        r.maxSeconds = nominal.seconds * 1.5;
        const koopman::GuardVerdict slower = koopman::assessFit(session_, r, plugins_->lookup());
        QCOMPARE(slower.decision, GuardDecision::RefusedTime);
        QVERIFY2(slower.reason.find("this machine's measured 1 GFLOP/s") != std::string::npos,
                 slower.reason.c_str());
    }
};

QTEST_GUILESS_MAIN(FitGuardTest)
#include "FitGuardTest.moc"
