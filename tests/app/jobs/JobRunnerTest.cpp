// JobRunner on the real plugins and the conformance pendulum session: fits and sweeps run
// through the job slot, so a second fit supersedes the first (whose outcome never arrives),
// a cancelled sweep delivers the cells it finished, a cancelled fit nothing, and outcomes arrive on the GUI thread; the session is
// shared with the workers, never copied.
#include "jobs/JobRunner.h"
#include "koopman/data/SessionIo.h"
#include "registry/PluginRegistry.h"

#include "TestSupport.h"

#include <QCoreApplication>
#include <QSignalSpy>
#include <QThread>
#include <QtTest>

#include <algorithm>
#include <memory>

namespace {

koopman::FitRequest linearFit(double ridge) {
    koopman::FitRequest r;
    r.config.model = "linear";
    r.config.basis = "monomial";
    r.config.basisParams["degree"] = 2;
    r.config.ridge = ridge; // tells the two fits apart
    return r;
}

/// A wait bound that still means "hung", not "slow": sanitized builds run the suite 2–5x
/// slower, and tests/CMakeLists.txt passes the factor it scales CTest's timeouts by.
int waitMs(int ms) {
    const int scale = qEnvironmentVariableIntValue("KW_TEST_TIMEOUT_SCALE");
    return ms * std::max(1, scale);
}

void flushDeliveries() {
    QCoreApplication::sendPostedEvents();
    QCoreApplication::processEvents();
}

} // namespace

class JobRunnerTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::shared_ptr<const koopman::Session> session_;

private slots:
    void initTestCase() {
        registry_ =
            std::make_unique<kw::PluginRegistry>(QStringList{QStringLiteral(KW_PLUGIN_DIR)});
        registry_->load();
        if (!registry_->basis("monomial") || !registry_->model("linear"))
            QSKIP("the monomial and linear plugins are not built");
        session_ = std::make_shared<const koopman::Session>(koopman::loadSession(
            (kwtest::dataDir() / "conformance" / "pendulum-session").string()));
    }

    void aSecondFitSupersedesTheFirst() {
        kw::JobRunner runner(*registry_, 1);
        QSignalSpy finished(&runner, &kw::JobRunner::fitFinished);
        QSignalSpy idle(&runner, &kw::JobRunner::idle);
        QSignalSpy started(&runner, &kw::JobRunner::started);
        QSignalSpy failed(&runner, &kw::JobRunner::failed);
        QThread* deliveredOn = nullptr;
        connect(&runner, &kw::JobRunner::fitFinished, this,
                [&deliveredOn] { deliveredOn = QThread::currentThread(); });
        const quint64 first = runner.startFit(session_, linearFit(0.0));
        const quint64 second = runner.startFit(session_, linearFit(1e-3));
        QVERIFY(second > first);
        QCOMPARE(started.count(), 2);
        QVERIFY(idle.wait(120000));
        runner.waitForDone();
        flushDeliveries();
        QVERIFY2(failed.isEmpty(),
                 failed.isEmpty() ? "" : qPrintable(failed.first().at(1).toString()));
        QCOMPARE(finished.count(), 1);
        QCOMPARE(finished.first().at(0).toULongLong(), second);
        const auto outcome =
            finished.first().at(1).value<std::shared_ptr<const koopman::FitOutcome>>();
        QVERIFY(outcome);
        QCOMPARE(outcome->config.ridge, 1e-3);
        QCOMPARE(outcome->status, koopman::FitStatus::Ok);
        QCOMPARE(idle.count(), 1);
        QCOMPARE(deliveredOn, QThread::currentThread());
    }

    void aCancelledSweepDeliversItsFinishedCells() {
        // Cancel is "stop here", not "throw it away": the cells already finished arrive,
        // marked cancelled, and none of them is a cell the stop interrupted.
        kw::JobRunner runner(*registry_, 1);
        QSignalSpy finished(&runner, &kw::JobRunner::sweepFinished);
        QSignalSpy failed(&runner, &kw::JobRunner::failed);
        QSignalSpy cancelled(&runner, &kw::JobRunner::cancelled);
        QSignalSpy idle(&runner, &kw::JobRunner::idle);
        QSignalSpy progress(&runner, &kw::JobRunner::progress);
        koopman::SweepRequest request;
        // Cells run largest first on the one thread: the lifted linear model on Fourier
        // degree 3 (2,400 functions, about 3 s), then degree 2 (624, about 0.5 s), so the
        // cancel at the first finished cell lands while the second runs and six are left.
        request.bases = {"monomial", "fourier"};
        request.models = {"linear"};
        request.degreeFrom = 1;
        request.degreeTo = 3;
        const quint64 g = runner.startSweep(session_, request);
        QVERIFY(runner.isBusy());
        QVERIFY(progress.wait(waitMs(120000))); // at least one cell finished
        const int total = progress.first().at(2).toInt();
        runner.cancel();
        QCOMPARE(cancelled.count(), 1);
        QCOMPARE(cancelled.first().at(0).toULongLong(), g);
        QVERIFY(runner.isStopping());
        QVERIFY(idle.wait(waitMs(120000)));
        QVERIFY(!runner.isBusy());
        QCOMPARE(failed.count(), 0);
        QCOMPARE(finished.count(), 1);
        const auto result =
            finished.first().at(1).value<std::shared_ptr<const koopman::SweepResult>>();
        QVERIFY(result);
        QVERIFY(result->cancelled);
        QVERIFY(!result->cells.empty());
        QVERIFY(int(result->cells.size()) < total);
        for (const koopman::SweepCell& c : result->cells)
            QVERIFY2(c.outcome.reason != "cancelled", c.label().c_str());
    }

    void cancellingAFitDropsIt() {
        kw::JobRunner runner(*registry_, 1);
        QSignalSpy finished(&runner, &kw::JobRunner::fitFinished);
        QSignalSpy idle(&runner, &kw::JobRunner::idle);
        runner.startFit(session_, linearFit(0.0));
        runner.cancel();
        QVERIFY(!runner.isBusy());
        QCOMPARE(idle.count(), 1);
        runner.waitForDone();
        flushDeliveries();
        QCOMPARE(finished.count(), 0);
    }

    void theSessionIsSharedNotCopied() {
        // The runner holds the caller's session while the fit runs and lets it go after.
        kw::JobRunner runner(*registry_, 1);
        QSignalSpy idle(&runner, &kw::JobRunner::idle);
        const long before = session_.use_count();
        runner.startFit(session_, linearFit(0.0));
        QVERIFY(idle.wait(120000));
        runner.waitForDone();
        QTRY_COMPARE(session_.use_count(), before);
    }
};

QTEST_GUILESS_MAIN(JobRunnerTest)
#include "JobRunnerTest.moc"
