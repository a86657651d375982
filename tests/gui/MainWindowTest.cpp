// The workbench window, offscreen: open a session, watch the dimension labels follow the
// setup, fit and sweep through the buttons, cancel, export every format, round-trip a
// workspace, and see a broken plugin in the Log panel.
#include "gui/MainWindow.h"
#include "gui/ResultsExport.h"
#include "gui/panels/LogPanel.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "gui/panels/SessionPanel.h"
#include "gui/plots/PlotExport.h"
#include "jobs/JobRunner.h"
#include "koopman/data/SessionIo.h"
#include "registry/PluginRegistry.h"

#include "TestSupport.h"

#include <QAction>
#include <QDir>
#include <QDockWidget>
#include <QPushButton>
#include <QRegularExpression>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardItemModel>
#include <QSvgRenderer>
#include <QTableView>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>
#include <qcustomplot.h>

#include <cmath>

namespace {

QString pendulum() {
    return QString::fromStdString((kwtest::dataDir() / "conformance" / "pendulum-session").string());
}

} // namespace

class MainWindowTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::unique_ptr<kw::MainWindow> window_;

    bool waitForJob(int timeoutMs = 120000) {
        QSignalSpy spy(window_.get(), &kw::MainWindow::jobFinished);
        return spy.wait(timeoutMs);
    }

private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        registry_ = std::make_unique<kw::PluginRegistry>(
            QStringList{QStringLiteral(KW_PLUGIN_DIR), QStringLiteral(KW_TEST_PLUGIN_DIR)});
        registry_->load();
        window_ = std::make_unique<kw::MainWindow>(*registry_);
        window_->show();
        QVERIFY(window_->openPath(pendulum()));
    }

    void sessionPanelShowsTheRuns() {
        auto* runs = window_->sessionPanel()->findChild<QTableWidget*>(QStringLiteral("runsTable"));
        QVERIFY(runs);
        QCOMPARE(runs->rowCount(), 2);
        QCOMPARE(runs->item(0, 0)->text(), QStringLiteral("run-1"));
        QCOMPARE(runs->item(0, 1)->text(), QStringLiteral("split"));
        QCOMPARE(runs->item(0, 3)->text(), QStringLiteral("1000"));
        QCOMPARE(runs->item(1, 4)->text(), QStringLiteral("1"));
    }

    void dimensionLabelsFollowTheSetup() {
        // Pendulum: n = 1, m = 2, d = 1 → q = 4 (KLM), p = 6 (KNM).
        kw::ModelSetupPanel* setup = window_->modelSetupPanel();
        setup->setModel(QStringLiteral("linear"));
        setup->setBasis(QStringLiteral("monomial"));
        setup->setDelays(1);
        setup->setDegree(2);
        QCOMPARE(setup->labelText(QStringLiteral("basisDim")), QStringLiteral("14"));
        QCOMPARE(setup->labelText(QStringLiteral("liftedDim")), QStringLiteral("15"));
        QCOMPARE(setup->labelText(QStringLiteral("regressorDim")), QStringLiteral("17"));
        setup->setBasis(QStringLiteral("fourier"));
        QCOMPARE(setup->labelText(QStringLiteral("basisDim")), QStringLiteral("624"));
        setup->setModel(QStringLiteral("nonlinear"));
        QCOMPARE(setup->labelText(QStringLiteral("basisDim")), QStringLiteral("15,624"));
        setup->setDegree(6); // 13^6 − 1 functions: too wide for its features, but the kernel
                             // route takes it (docs/kernel-route.md)
        QCOMPARE(setup->labelText(QStringLiteral("basisDim")), QStringLiteral("4,826,808"));
        QVERIFY(!setup->wouldBeRefused());
        setup->setModel(QStringLiteral("linear"));
        setup->setDegree(8); // 17^4 − 1 functions; the lifted rollout needs A (N x N): refused
        QVERIFY(setup->wouldBeRefused());
        QVERIFY(setup->labelText(QStringLiteral("guard")).contains(QStringLiteral("refused")));
        setup->setModel(QStringLiteral("nonlinear"));
        setup->setBasis(QStringLiteral("monomial"));
        setup->setDegree(2);
        QVERIFY(!setup->wouldBeRefused());
    }

    void fitThroughTheButtonMatchesRunFit() {
        kw::ModelSetupPanel* setup = window_->modelSetupPanel();
        setup->setModel(QStringLiteral("nonlinear"));
        setup->setBasis(QStringLiteral("monomial"));
        setup->setDegree(2);
        setup->setDelays(1);
        const int before = window_->resultsPanel()->rowCount();
        auto* fit = setup->findChild<QPushButton*>(QStringLiteral("fitButton"));
        QVERIFY(fit);
        QTest::mouseClick(fit, Qt::LeftButton);
        QVERIFY(waitForJob());
        QCOMPARE(window_->resultsPanel()->rowCount(), before + 1);
        const kw::ResultEntry& e = window_->resultsPanel()->entry(before);
        const koopman::FitOutcome direct = koopman::runFit(
            window_->sessionPanel()->session(), setup->fitRequest(), registry_->lookup());
        QVERIFY(e.outcome->test.nrmse && direct.test.nrmse);
        QCOMPARE(*e.outcome->test.nrmse, *direct.test.nrmse);
        const QString shown = window_->resultsPanel()->model()->item(before, kw::ResultsPanel::Prediction)->text();
        QCOMPARE(shown.toDouble(), QString::number(*direct.test.nrmse, 'g', 4).toDouble());
        // The traces of the new fit are drawn off-thread, then shown.
        QSignalSpy traces(window_->plotsPanel(), &kw::PlotsPanel::tracesShown);
        if (window_->plotsPanel()->tracesShownCount() == 0)
            QVERIFY(traces.wait(30000));
        QVERIFY(window_->plotsPanel()->tracePlot()->graphCount() >= 2);
    }

    void tracesToggleBetweenModelingAndPrediction() {
        // Pendulum: run-1 is split at 1000 (its first 1000 rows train), run-2 is a test run
        // with a gap at 299, so the prediction view has three parts and the modeling view one.
        kw::PlotsPanel* plots = window_->plotsPanel();
        const koopman::Session& session = window_->sessionPanel()->session();
        QSignalSpy shown(plots, &kw::PlotsPanel::tracesShown);
        plots->setTraceRole(koopman::PartRole::Train);
        QVERIFY(shown.wait(30000));
        const kw::TraceSet* train = plots->currentTraces();
        QVERIFY(train);
        QVERIFY2(train->title.contains(QStringLiteral("modeling NRMSE")), qPrintable(train->title));
        QCOMPARE(train->time.size(), 1000);
        QCOMPARE(train->measured.size(), std::size_t(1)); // one panel per output
        QCOMPARE(train->measured[0][0], session.runs[0].y(0, 0));
        QCOMPARE(train->measured[0][999], session.runs[0].y(999, 0));
        QVERIFY(std::isnan(train->predicted[0][0])); // d = 1: the model starts at k = 1
        QVERIFY(std::isfinite(train->predicted[0][500]));
        QCOMPARE(plots->tracePlot()->graphCount(), 2);
        // The cursor read-out names the nearest sample's time and both values.
        const QString readout = plots->readoutAt(train->time[10] + 0.001, 0);
        QVERIFY2(readout.contains(QString::number(train->time[10], 'f', 3)), qPrintable(readout));
        QVERIFY2(readout.contains(QString::number(train->measured[0][10], 'g', 5)), qPrintable(readout));
        QVERIFY2(readout.contains(QString::number(train->predicted[0][10], 'g', 5)), qPrintable(readout));

        plots->setTraceRole(koopman::PartRole::Test);
        QVERIFY(shown.wait(30000));
        const kw::TraceSet* test = plots->currentTraces();
        QVERIFY(test->title.contains(QStringLiteral("test NRMSE")));
        const int testSamples = int(session.runs[0].samples()) - 1000 + int(session.runs[1].samples());
        QCOMPARE(test->time.size(), testSamples + 2); // two NaN rows separate the three parts
    }

    void refusedFitBecomesAMessage() {
        kw::ModelSetupPanel* setup = window_->modelSetupPanel();
        setup->setModel(QStringLiteral("linear")); // the lifted rollout: no kernel route
        setup->setBasis(QStringLiteral("fourier"));
        setup->setDegree(8);
        QVERIFY(setup->wouldBeRefused());
        const int before = window_->resultsPanel()->rowCount();
        window_->runFit();
        QVERIFY(waitForJob());
        QCOMPARE(window_->resultsPanel()->rowCount(), before + 1);
        QCOMPARE(window_->resultsPanel()->entry(before).outcome->status, koopman::FitStatus::Refused);
        QVERIFY2(window_->statusText().contains(QStringLiteral("refused")), qPrintable(window_->statusText()));
        const QString shown = window_->resultsPanel()->model()->item(before, kw::ResultsPanel::Prediction)->text();
        QCOMPARE(shown, QStringLiteral("refused"));
        // Selecting the refused row clears the traces instead of drawing stale ones.
        window_->resultsPanel()->selectRow(before);
        QVERIFY(!window_->plotsPanel()->currentTraces());
        setup->setModel(QStringLiteral("nonlinear"));
        setup->setBasis(QStringLiteral("monomial"));
        setup->setDegree(2);
    }

    void sweepThroughTheButtonKeepsTheEventLoopTurning() {
        kw::ModelSetupPanel* setup = window_->modelSetupPanel();
        setup->setSweepBases({QStringLiteral("monomial"), QStringLiteral("hermite")});
        setup->setSweepModels({QStringLiteral("linear"), QStringLiteral("nonlinear")});
        setup->setSweepDegrees(1, 2);
        int ticks = 0;
        QTimer probe;
        connect(&probe, &QTimer::timeout, [&ticks] { ++ticks; });
        probe.start(10);
        QTest::mouseClick(setup->findChild<QPushButton*>(QStringLiteral("sweepButton")), Qt::LeftButton);
        QVERIFY(waitForJob());
        probe.stop();
        QVERIFY2(ticks > 0, "the event loop must keep turning during a sweep");
        const auto sweep = window_->resultsPanel()->lastSweep();
        QVERIFY(sweep);
        // 2 bases × 2 models × 2 degrees + 1 SSM baseline.
        QCOMPARE(int(sweep->cells.size()), 9);
        int sweepRows = 0;
        for (const kw::ResultEntry& e : window_->resultsPanel()->entries())
            sweepRows += e.sweep ? 1 : 0;
        QCOMPARE(sweepRows, 9);
        QVERIFY(window_->plotsPanel()->predictionBars()->plottableCount() > 0);

        // Improvement over the SSM: the sweep's own for its cells, (NRMSE_SSM − NRMSE)/NRMSE_SSM
        // against that same baseline for the single fit made before.
        const kw::ResultsPanel* results = window_->resultsPanel();
        const koopman::SweepCell* ssm = sweep->baselineFor(1);
        QVERIFY(ssm && ssm->outcome.test.nrmse);
        auto percent = [](double v) { return QStringLiteral("%1%2 %").arg(QLatin1String(v >= 0 ? "+" : "")).arg(100 * v, 0, 'f', 1); };
        for (int r = 0; r < results->rowCount(); ++r) {
            const kw::ResultEntry& e = results->entry(r);
            const QString shown = results->model()->item(r, kw::ResultsPanel::Improvement)->text();
            if (e.cell && e.cell->baseline) {
                QCOMPARE(shown, QStringLiteral("—"));
            } else if (e.outcome->test.nrmse) {
                const double expected = (*ssm->outcome.test.nrmse - *e.outcome->test.nrmse) / *ssm->outcome.test.nrmse;
                QCOMPARE(shown, percent(expected));
                if (e.cell)
                    QCOMPARE(*sweep->improvementOf(*e.cell).test, expected);
            }
        }
        QVERIFY(!results->entry(0).sweep); // the single fit kept its row
        QVERIFY(results->entry(0).improvement && results->entry(0).improvement->test);
    }

    void cancellingASweepKeepsOnlyWhatItFinished() {
        // Cancel stops the sweep after the cells running now; what it finished arrives,
        // marked cancelled (nothing if no cell was done). SessionSwitchTest checks the rows.
        const auto before = window_->resultsPanel()->lastSweep();
        kw::ModelSetupPanel* setup = window_->modelSetupPanel();
        setup->setSweepBases({QStringLiteral("monomial"), QStringLiteral("hermite"), QStringLiteral("sparse-fourier")});
        setup->setSweepModels({QStringLiteral("linear"), QStringLiteral("bilinear"), QStringLiteral("nonlinear")});
        setup->setSweepDegrees(1, 3);
        QSignalSpy cancelled(window_->jobRunner(), &kw::JobRunner::cancelled);
        window_->runSweep();
        QVERIFY(window_->jobRunner()->isBusy());
        window_->cancelJob();
        QCOMPARE(cancelled.count(), 1);
        QVERIFY(waitForJob());
        QVERIFY(!window_->jobRunner()->isBusy());
        const auto after = window_->resultsPanel()->lastSweep();
        QVERIFY(after == before || after->cancelled);
    }

    void exportsWriteEveryFormat() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        QCustomPlot* plot = window_->plotsPanel()->predictionBars();
        QCOMPARE(kw::exportPlot(plot, dir.filePath("bars.png"), 640, 400), QString());
        QCOMPARE(QImage(dir.filePath("bars.png")).size(), QSize(640, 400));
        QCOMPARE(kw::exportPlot(plot, dir.filePath("bars.pdf"), 640, 400), QString());
        QFile pdf(dir.filePath("bars.pdf"));
        QVERIFY(pdf.open(QIODevice::ReadOnly));
        QVERIFY(pdf.read(5).startsWith("%PDF"));
        QCOMPARE(kw::exportPlot(plot, dir.filePath("bars.svg"), 640, 400), QString());
        QVERIFY(QSvgRenderer(dir.filePath("bars.svg")).isValid());
        QVERIFY(!kw::exportPlot(plot, dir.filePath("bars.bmp"), 640, 400).isEmpty());

        const QStandardItemModel& model = *window_->resultsPanel()->model();
        for (const char* suffix : {"csv", "md", "tex", "json"})
            QCOMPARE(kw::exportResultsTable(model, dir.filePath(QStringLiteral("results.") + suffix)), QString());
        QFile csv(dir.filePath("results.csv"));
        QVERIFY(csv.open(QIODevice::ReadOnly));
        const QList<QByteArray> lines = csv.readAll().split('\n');
        QCOMPARE(lines.first().split(',').size(), int(kw::ResultsPanel::ColumnCount));
        QCOMPARE(lines.size() - 2, model.rowCount()); // header + trailing newline

        QCOMPARE(window_->exportEverything(dir.filePath("report")), QString());
        QVERIFY(QFileInfo::exists(dir.filePath("report/tables.md")));
        QVERIFY(QFileInfo::exists(dir.filePath("report/results.json")));
    }

    void workspaceRoundTrip() {
        // Every field is covered by WorkspaceTest; here: the window's own results survive.
        QTemporaryDir dir;
        const QString path = dir.filePath("study.kwworkspace");
        QCOMPARE(window_->saveWorkspace(path), QString());
        const int rows = window_->resultsPanel()->rowCount();
        kw::MainWindow other(*registry_);
        QCOMPARE(other.openWorkspace(path), QString());
        QCOMPARE(other.resultsPanel()->rowCount(), rows);
        QCOMPARE(other.sessionPanel()->session().runs.size(), std::size_t(2));
        for (int r = 0; r < rows; ++r)
            QCOMPARE(
                other.resultsPanel()->model()->item(r, kw::ResultsPanel::Prediction)->text(),
                window_->resultsPanel()->model()->item(r, kw::ResultsPanel::Prediction)->text());
    }

    void recentFilesAndLayoutAreRemembered() {
        // QStandardPaths test mode keeps these settings away from the user's.
        const QString opened = QFileInfo(pendulum()).absoluteFilePath();
        QCOMPARE(QSettings().value(QStringLiteral("recentFiles")).toStringList().value(0), opened);
        QStringList menuEntries;
        // "&1 /path": the entry's number is its mnemonic, a '&' of the path is doubled.
        for (const QAction* a : window_->findChildren<QAction*>())
            menuEntries << a->text().remove(QRegularExpression(QStringLiteral("^&\\d "))).replace(QStringLiteral("&&"), QStringLiteral("&"));
        QVERIFY(menuEntries.contains(opened));
        QSize saved;
        {
            kw::MainWindow other(*registry_);
            other.resize(1500, 950); // above the docks' minimum size
            saved = other.size();
        } // the layout is saved when a window closes
        QCOMPARE(saved, QSize(1500, 950));
        QVERIFY(!QSettings().value(QStringLiteral("window/state")).toByteArray().isEmpty());
        kw::MainWindow restored(*registry_);
        QCOMPARE(restored.size(), saved);
    }

    void emergencyStopStaysOnScreen() {
#ifdef KW_HAVE_SERIAL
        auto* serialDock = window_->findChild<QDockWidget*>(QStringLiteral("serialDock"));
        QVERIFY(serialDock);
        serialDock->close(); // even with the Serial dock closed
        auto* stop = window_->findChild<QPushButton*>(QStringLiteral("statusEmergencyStop"));
        QVERIFY(stop);
        QVERIFY(stop->isVisible());
        QVERIFY(stop->isEnabled());
        serialDock->show();
#else
        QSKIP("built without the serial panel");
#endif
    }

    void brokenPluginShowsInTheLog() {
        const QString log = window_->logPanel()->text();
        QVERIFY2(log.contains(QStringLiteral("kwtest_c_wrong_api")), qPrintable(log));
        QVERIFY(log.contains(QStringLiteral("API version 99")));
    }

    void badSessionBecomesAMessage() {
        QVERIFY(!window_->openPath(QStringLiteral("/nonexistent/session")));
        QVERIFY(window_->logPanel()->text().contains(QStringLiteral("/nonexistent/session")));
    }

    void constantChannelBecomesAMessage() {
        // A session whose input never moves: the scaling cannot divide by its range. Whether
        // the loader or the fit notices, the window says so and keeps running.
        QTemporaryDir dir;
        QVERIFY(QDir(dir.path()).mkpath("runs"));
        QFile json(dir.filePath("session.json"));
        QVERIFY(json.open(QIODevice::WriteOnly));
        json.write(R"({"format": "koopman-session", "version": 1, "name": "constant-input",
            "sample_period": 0.1, "inputs": [{"name": "valve", "unit": "-"}],
            "outputs": [{"name": "angle", "unit": "deg"}],
            "runs": [{"name": "run-1", "file": "runs/run-1.csv", "split": 150}]})");
        json.close();
        QFile csv(dir.filePath("runs/run-1.csv"));
        QVERIFY(csv.open(QIODevice::WriteOnly));
        csv.write("t,valve,angle\n");
        for (int k = 0; k < 200; ++k)
            csv.write(QStringLiteral("%1,0.5,%2\n").arg(0.1 * k).arg(std::sin(0.1 * k)).toUtf8());
        csv.close();
        kw::MainWindow window(*registry_);
        if (!window.openPath(dir.path())) {
            QVERIFY(window.logPanel()->text().contains(QStringLiteral("valve")));
            return;
        }
        window.modelSetupPanel()->setModel(QStringLiteral("linear"));
        window.modelSetupPanel()->setBasis(QStringLiteral("monomial"));
        window.modelSetupPanel()->setDegree(2);
        QSignalSpy done(&window, &kw::MainWindow::jobFinished);
        window.runFit();
        QVERIFY(done.wait(60000));
        QVERIFY2(window.statusText().contains(QStringLiteral("valve")), qPrintable(window.statusText()));
        QVERIFY(window.logPanel()->text().contains(QStringLiteral("valve")));
    }

    void shortcutsRunTheMenuActions() {
        QMap<QString, QString> byKey;
        for (const QAction* a : window_->findChildren<QAction*>())
            if (!a->shortcut().isEmpty())
                byKey[a->shortcut().toString()] = QString(a->text()).remove(QLatin1Char('&')); // the mnemonic
        QCOMPARE(byKey.value("F5"), QStringLiteral("Fit"));
        QCOMPARE(byKey.value("F6"), QStringLiteral("Sweep"));
        QCOMPARE(byKey.value("Ctrl+."), QStringLiteral("Cancel"));
        QVERIFY(byKey.value("Ctrl+E").startsWith(QStringLiteral("Current plot")));
        QVERIFY(byKey.value("Ctrl+Shift+E").startsWith(QStringLiteral("Everything")));
        // F5 pressed on the window starts a fit; Ctrl+. cancels it.
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        QSignalSpy cancelled(window_->jobRunner(), &kw::JobRunner::cancelled);
        QTest::keyClick(window_.get(), Qt::Key_F5);
        QVERIFY(window_->jobRunner()->isBusy());
        QTest::keyClick(window_.get(), Qt::Key_Period, Qt::ControlModifier);
        QCOMPARE(cancelled.count(), 1);
        QVERIFY(!window_->jobRunner()->isBusy());
    }

    void cleanupTestCase() { window_.reset(); }
};

QTEST_MAIN(MainWindowTest)
#include "MainWindowTest.moc"
