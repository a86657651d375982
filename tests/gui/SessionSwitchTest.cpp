// No stale state, no silently lost work (issue 13 items 1 and 2), offscreen:
// - opening another session resets every panel that shows one session's data: the Role/Split
//   editor and the raw plot show the new session's run (a split chosen then is the new run's),
//   the traces, sweep figures and analysis are cleared, the result rows stay and name their
//   session, and an old row draws on its own session when selected again;
// - F5 during a sweep is refused with a message and the sweep goes on;
// - Cancel keeps the cells a sweep finished and the progress bar shows how far it got;
// - Quit with unsaved results or a running sweep asks (Save / Discard / Cancel).
#include "gui/MainWindow.h"
#include "gui/panels/AnalysisPanel.h"
#include "gui/panels/LogPanel.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "gui/panels/SessionPanel.h"
#include "jobs/JobRunner.h"
#include "registry/PluginRegistry.h"

#include "TestSupport.h"

#ifdef KW_HAVE_SERIAL
#include "RigHarness.h"
#include "gui/serial/ModelChooser.h"
#include "gui/serial/SerialPanel.h"

#include <QDoubleSpinBox>
#include <QPushButton>
#endif

#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QProgressBar>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <qcustomplot.h>

namespace {

QString pendulum() {
    return QString::fromStdString((kwtest::dataDir() / "conformance" / "pendulum-session").string());
}

QString demo() { return QStringLiteral(KW_DEMO_SESSION); }

} // namespace

class SessionSwitchTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::unique_ptr<kw::MainWindow> window_;
    QStringList questions_;
    QMessageBox::StandardButtons offered_;
    QMessageBox::StandardButton answer_ = QMessageBox::Cancel;

    bool waitForJob(int timeoutMs = 300000) {
        QSignalSpy spy(window_.get(), &kw::MainWindow::jobFinished);
        return spy.wait(timeoutMs);
    }

    bool waitForTraces() {
        QSignalSpy spy(window_->plotsPanel(), &kw::PlotsPanel::tracesShown);
        return window_->plotsPanel()->currentTraces() && !window_->plotsPanel()->tracesPending()
                   ? true
                   : spy.wait(60000);
    }

    void setFit(const QString& model, const QString& basis, int degree) {
        kw::ModelSetupPanel* setup = window_->modelSetupPanel();
        setup->setModel(model);
        setup->setBasis(basis);
        setup->setDegree(degree);
        setup->setDelays(1);
    }

    // A sweep with cells that take a while on the pendulum: cells run largest first, so the
    // lifted linear models on Fourier degrees 3 and 2 (2,400 and 624 functions, about 3 s and
    // 0.5 s here, longer under sanitizers) start first and a cancel at the first finished
    // cell lands while the other still runs. Degree 4 would only make the test slow (60 s).
    void setSlowSweep() {
        kw::ModelSetupPanel* setup = window_->modelSetupPanel();
        setup->setSweepBases({QStringLiteral("monomial"), QStringLiteral("fourier")});
        setup->setSweepModels({QStringLiteral("linear")});
        setup->setSweepDegrees(1, 3);
    }

    int sweepRows() const {
        int n = 0;
        for (const kw::ResultEntry& e : window_->resultsPanel()->entries())
            n += e.sweep ? 1 : 0;
        return n;
    }

private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        registry_ = std::make_unique<kw::PluginRegistry>(QStringList{QStringLiteral(KW_PLUGIN_DIR)});
        registry_->load();
        window_ = std::make_unique<kw::MainWindow>(*registry_);
        window_->setClosePrompt([this](const QString& q, QMessageBox::StandardButtons b) {
            questions_ << q;
            offered_ = b;
            return answer_;
        });
        window_->show();
        QVERIFY(window_->openPath(pendulum()));
    }

    void switchingSessionsResetsEveryPanel() {
        kw::SessionPanel* session = window_->sessionPanel();
        auto* runs = session->findChild<QTableWidget*>(QStringLiteral("runsTable"));
        auto* role = session->findChild<QComboBox*>(QStringLiteral("roleCombo"));
        auto* split = session->findChild<QSpinBox*>(QStringLiteral("splitSpin"));
        auto* raw = session->findChild<QCustomPlot*>();
        QVERIFY(runs && role && split && raw);
        // Session A, the pendulum: run-1 (1,400 rows, split at 1,000) selected.
        runs->setCurrentCell(0, 0);
        QCOMPARE(split->value(), 1000);
        // A fit and a small sweep on A: traces, bars and an analysis are shown.
        setFit(QStringLiteral("nonlinear"), QStringLiteral("monomial"), 2);
        window_->runFit();
        QVERIFY(waitForJob());
        QVERIFY(waitForTraces());
        kw::ModelSetupPanel* setup = window_->modelSetupPanel();
        setup->setSweepBases({QStringLiteral("monomial")});
        setup->setSweepModels({QStringLiteral("linear")});
        setup->setSweepDegrees(1, 2);
        window_->runSweep();
        QVERIFY(waitForJob());
        QVERIFY(window_->plotsPanel()->predictionBars()->plottableCount() > 0);
        window_->resultsPanel()->selectRow(0);
        QVERIFY(waitForTraces());
        QVERIFY(window_->plotsPanel()->tracePlot()->graphCount() > 0);
        const int rowsOfA = window_->resultsPanel()->rowCount();

        // Session B, the demo: its first run has 600 rows and trains.
        QVERIFY(window_->openPath(demo()));
        const koopman::Run& first = session->session().runs.front();
        QCOMPARE(first.samples(), koopman::Index(600));
        QCOMPARE(session->shownRun(), 0);
        QCOMPARE(role->currentText(), QStringLiteral("train"));
        QCOMPARE(split->maximum(), 599);
        QVERIFY(!split->isEnabled());
        QCOMPARE(raw->graph(0)->dataCount(), 600); // B's run, not A's 1,400 rows
        // Nothing of A is drawn any more.
        QVERIFY(!window_->resultsPanel()->selected());
        QVERIFY(!window_->plotsPanel()->currentTraces());
        QCOMPARE(window_->plotsPanel()->tracePlot()->graphCount(), 0);
        QCOMPARE(window_->plotsPanel()->predictionBars()->plottableCount(), 0);
        QCOMPARE(window_->plotsPanel()->modelingBars()->plottableCount(), 0);
        QCOMPARE(window_->plotsPanel()->degreePlot()->graphCount(), 0);
        QVERIFY(!window_->analysisPanel()->current());
        QVERIFY(!window_->analysisPanel()->pending());
        // A's rows stay, named.
        QCOMPARE(window_->resultsPanel()->rowCount(), rowsOfA);
        const QStandardItemModel* table = window_->resultsPanel()->model();
        for (int r = 0; r < rowsOfA; ++r)
            QCOMPARE(table->item(r, kw::ResultsPanel::Session)->text(), QStringLiteral("pendulum-conformance"));

        // "split" on B's first run splits B's run: at 80 % of its 600 rows, not at A's 1,000.
        role->setCurrentIndex(2);
        emit role->activated(2);
        QCOMPARE(session->session().runs.front().role, koopman::RunRole::Split);
        QCOMPARE(session->session().runs.front().split, std::size_t(480));
        QCOMPARE(runs->item(0, 3)->text(), QStringLiteral("480"));

        // A fit on B names B; A's fit, selected again, draws on A's own session.
        setFit(QStringLiteral("nonlinear"), QStringLiteral("monomial"), 2);
        window_->runFit();
        QVERIFY(waitForJob());
        QCOMPARE(table->item(rowsOfA, kw::ResultsPanel::Session)->text(), QStringLiteral("demo-pneumatic-finger"));
        QVERIFY(waitForTraces());
        // Prediction on B: rows 480 … 599 of train-01 and test-01's 200, one NaN row between.
        QCOMPARE(window_->plotsPanel()->currentTraces()->time.size(), 120 + 200 + 1);
        window_->resultsPanel()->selectRow(0);
        QVERIFY(waitForTraces());
        // Prediction on A: run-1 after 1,000, run-2 in its two parts, two NaN rows between.
        QCOMPARE(window_->plotsPanel()->currentTraces()->time.size(), 400 + 600 + 2);
    }

    void f5DuringASweepIsRefusedWithAMessage() {
        QVERIFY(window_->openPath(pendulum()));
        kw::ModelSetupPanel* setup = window_->modelSetupPanel();
        setup->setSweepBases({QStringLiteral("monomial")});
        setup->setSweepModels({QStringLiteral("linear"), QStringLiteral("nonlinear")});
        setup->setSweepDegrees(1, 2);
        setFit(QStringLiteral("nonlinear"), QStringLiteral("monomial"), 2);
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        QTest::keyClick(window_.get(), Qt::Key_F6); // the sweep
        QVERIFY(window_->jobRunner()->isBusy());
        const quint64 sweep = window_->jobRunner()->generation();
        QTest::keyClick(window_.get(), Qt::Key_F5); // a fit on top of it: refused, said
        QCOMPARE(window_->jobRunner()->generation(), sweep);
        QVERIFY(window_->jobRunner()->isBusy());
        QVERIFY2(window_->statusText().contains(QStringLiteral("A sweep is running")), qPrintable(window_->statusText()));
        QVERIFY(window_->logPanel()->text().contains(QStringLiteral("the fit was not started")));
        // The sweep was not killed: its cells arrive, all of them.
        QVERIFY(waitForJob());
        const auto result = window_->resultsPanel()->lastSweep();
        QVERIFY(result);
        QVERIFY(!result->cancelled);
        QCOMPARE(int(result->cells.size()), 5); // 1 basis × 2 models × 2 degrees + the SSM
        QCOMPARE(sweepRows(), 5);
    }

    void cancelKeepsTheFinishedCells() {
        setSlowSweep();
        QSignalSpy progress(window_->jobRunner(), &kw::JobRunner::progress);
        window_->runSweep();
        QVERIFY(progress.wait(300000)); // a cell is finished
        const int total = progress.last().at(2).toInt();
        window_->cancelJob();
        QVERIFY(window_->jobRunner()->isBusy()); // stopping after the cells running now
        QVERIFY(window_->statusText().contains(QStringLiteral("finished cells are kept")));
        QVERIFY(waitForJob());
        const auto result = window_->resultsPanel()->lastSweep();
        QVERIFY(result);
        QVERIFY(result->cancelled);
        const int kept = int(result->cells.size());
        QVERIFY(kept >= 1);
        QVERIFY2(kept < total, qPrintable(QStringLiteral("%1 of %2").arg(kept).arg(total)));
        QCOMPARE(sweepRows(), kept);
        // The bar shows the share done, not 100 %.
        const QProgressBar* bar = window_->progressBar();
        QCOMPARE(bar->maximum(), total);
        QCOMPARE(bar->value(), kept);
        QVERIFY2(window_->statusText().contains(QStringLiteral("%1 of %2 cells finished").arg(kept).arg(total)),
                 qPrintable(window_->statusText()));
        QVERIFY(window_->logPanel()->text().contains(QStringLiteral("Sweep cancelled")));
    }

    void quitWithUnsavedWorkAsks() {
        QVERIFY(window_->hasUnsavedResults());
        // Cancel: the window stays.
        answer_ = QMessageBox::Cancel;
        QVERIFY(!window_->close());
        QVERIFY(window_->isVisible());
        QCOMPARE(questions_.size(), 1);
        QVERIFY2(questions_.last().contains(QStringLiteral("results not saved")), qPrintable(questions_.last()));
        QVERIFY(offered_.testFlag(QMessageBox::Save) && offered_.testFlag(QMessageBox::Discard));

        // A running sweep is named too, and Cancel leaves it running.
        setSlowSweep();
        window_->runSweep();
        QVERIFY(!window_->close());
        QCOMPARE(questions_.size(), 2);
        QVERIFY2(questions_.last().contains(QStringLiteral("sweep still running")), qPrintable(questions_.last()));
        QVERIFY(window_->jobRunner()->isBusy());
        window_->cancelJob();
        QVERIFY(waitForJob());

        // Save: the workspace is written, then the window closes.
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("before-quit.kwworkspace"));
        window_->setWorkspacePathPrompt([path] { return path; });
        answer_ = QMessageBox::Save;
        QVERIFY(window_->close());
        QVERIFY(!window_->isVisible());
        QVERIFY(QFileInfo::exists(path));
        QVERIFY(!window_->hasUnsavedResults());

        // Nothing unsaved, nothing running: no question.
        window_->show();
        QVERIFY(window_->close());
        QCOMPARE(questions_.size(), 3);
    }

    void quitDuringASweepWithDiscardStopsIt() {
        kw::MainWindow other(*registry_);
        int asked = 0;
        other.setClosePrompt([&asked](const QString&, QMessageBox::StandardButtons buttons) {
            ++asked;
            return buttons.testFlag(QMessageBox::Save) ? QMessageBox::Cancel : QMessageBox::Discard;
        });
        other.show();
        QVERIFY(other.openPath(pendulum()));
        other.modelSetupPanel()->setSweepBases({QStringLiteral("monomial"), QStringLiteral("fourier")});
        other.modelSetupPanel()->setSweepModels({QStringLiteral("linear")});
        other.modelSetupPanel()->setSweepDegrees(1, 3); // the window waits for its cells
        other.runSweep();
        QVERIFY(other.jobRunner()->isBusy());
        QVERIFY(other.close()); // nothing unsaved yet: Discard offered, Save not
        QCOMPARE(asked, 1);
        QVERIFY(other.jobRunner()->isStopping());
    }

    void quitDuringARecordingAsks() {
#ifdef KW_HAVE_SERIAL
        kw::serial::VirtualRigOptions options;
        options.rig = "soft3d";
        options.speed = 1; // real time: a 60 s run is still recording when we quit
        kwtest::RigHarness rig(options);
        kw::MainWindow other(*registry_);
        QStringList asked;
        QMessageBox::StandardButton reply = QMessageBox::Cancel;
        other.setClosePrompt([&](const QString& q, QMessageBox::StandardButtons) {
            asked << q;
            return reply;
        });
        other.show();
        auto* panel = other.findChild<kw::SerialPanel*>(QStringLiteral("serialPanel"));
        QVERIFY(panel);
        panel->setSessionFolder(rig.dir.filePath(QStringLiteral("quit-session")));
        panel->findChild<QComboBox*>(QStringLiteral("serialPort"))->setCurrentText(rig.server->devicePath());
        QTest::mouseClick(panel->findChild<QPushButton*>(QStringLiteral("serialConnect")), Qt::LeftButton);
        QPushButton* start = nullptr;
        for (QPushButton* b : panel->findChildren<QPushButton*>())
            if (b->text() == QStringLiteral("Start"))
                start = b;
        QVERIFY(start);
        QTRY_VERIFY_WITH_TIMEOUT(start->isEnabled(), 10000); // connected, identified
        panel->findChild<QDoubleSpinBox*>(QStringLiteral("serialDuration"))->setValue(60.0);
        QTest::mouseClick(start, Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(panel->isRecording(), 10000);
        QVERIFY(!other.close()); // Cancel: still recording
        QCOMPARE(asked.size(), 1);
        QVERIFY2(asked.last().contains(QStringLiteral("recording in progress")), qPrintable(asked.last()));
        QVERIFY(panel->isRecording());
        reply = QMessageBox::Discard;
        QVERIFY(other.close());
        QTRY_VERIFY_WITH_TIMEOUT(!panel->isRecording(), 10000); // ended (incomplete), rig SAFE
#else
        QSKIP("built without the serial panel");
#endif
    }

    // A run recorded into the open session reloads it; the fit chosen in the Control tab stays
    // selected and chosen for the next run. Opening another session still forgets it.
    void aRecordedRunKeepsTheSelectedFitChosen() {
#ifdef KW_HAVE_SERIAL
        QTemporaryDir dir;
        const QString folder = dir.filePath(QStringLiteral("demo"));
        QVERIFY(QDir().mkpath(folder + QStringLiteral("/runs")));
        for (const QString& file : {QStringLiteral("session.json"), QStringLiteral("runs/train-01.csv"),
                                    QStringLiteral("runs/test-01.csv")})
            QVERIFY(QFile::copy(demo() + QLatin1Char('/') + file, folder + QLatin1Char('/') + file));
        QVERIFY(window_->openPath(folder));
        setFit(QStringLiteral("linear"), QStringLiteral("monomial"), 2);
        window_->runFit();
        QVERIFY(waitForJob());
        QVERIFY(waitForTraces());
        kw::ResultsPanel* results = window_->resultsPanel();
        const kw::ResultEntry* fitted = results->selected();
        QVERIFY(fitted);
        auto* panel = window_->findChild<kw::SerialPanel*>(QStringLiteral("serialPanel"));
        QVERIFY(panel);
        auto* control = panel->findChild<QComboBox*>(QStringLiteral("controlModel"));
        QVERIFY(control);
        const int entry = control->findData(kw::ModelChooser::kFitted);
        QVERIFY(entry >= 0);
        control->setCurrentIndex(entry);
        emit control->activated(entry);

        // What the panel sends when a run is written into the session's folder.
        emit panel->runRecorded(folder, QStringLiteral("ctl-01"), true);
        QCOMPARE(results->selected(), fitted);
        QCOMPARE(control->currentData().toString(), kw::ModelChooser::kFitted);
        QVERIFY(control->currentText().startsWith(QStringLiteral("Selected fit: linear monomial")));
        QVERIFY(waitForTraces()); // drawn again after the reload cleared the plots
        QVERIFY(window_->plotsPanel()->tracePlot()->graphCount() > 0);

        QVERIFY(window_->openPath(pendulum()));
        QVERIFY(!results->selected());
        QCOMPARE(control->currentData().toString(), QString()); // "None"
        QCOMPARE(control->findData(kw::ModelChooser::kFitted), -1);
#else
        QSKIP("built without the serial panel");
#endif
    }

    void cleanupTestCase() { window_.reset(); }
};

QTEST_MAIN(SessionSwitchTest)
#include "SessionSwitchTest.moc"
