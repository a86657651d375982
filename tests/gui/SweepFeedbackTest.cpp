// Sweep feedback (issue 13 item 6), offscreen: while a real small sweep runs, the status line
// names the cell running now (not the last one finished), shows the time elapsed and, once
// work is done, the time left; the progress bar moves by the guard's estimated work per cell
// (koopman::planSweep, the estimates largestFirst orders by), not by the cell count, so the
// large first cell does not count for 1/N.
#include "gui/SweepFeedback.h"
#include "gui/MainWindow.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/SessionPanel.h"
#include "jobs/JobRunner.h"
#include "registry/PluginRegistry.h"

#include "GuiFixture.h"

#include <QProgressBar>
#include <QSignalSpy>
#include <QtTest>

#include <cmath>
#include <map>

namespace {

struct Seen {
    koopman::SweepStatus status;
    QString line; ///< the window's status line right after the event
    int bar = 0;
    int barMaximum = 0;
};

} // namespace

class SweepFeedbackTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;

private slots:
    void initTestCase() {
        registry_ = kwtest::loadPlugins();
    }

    void theLineReadsAsAPersonWouldSayIt() {
        koopman::SweepStatus s;
        s.done = 1;
        s.total = 4;
        s.running = {"monomial/linear degree=3 d=1", "ssm d=1"};
        s.doneWork = 25.0;
        s.totalWork = 100.0;
        QCOMPARE(kw::SweepFeedback::describe(s, 125.0),
                 QStringLiteral("Sweep: 1 of 4 cells, 25 % of the estimated work · running "
                                "monomial/linear degree=3 d=1 and 1 more · 2 min 05 s elapsed, "
                                "about 6 min left"));
        QCOMPARE(kw::SweepFeedback::clockText(40.4), QStringLiteral("40 s"));
        QCOMPARE(kw::SweepFeedback::clockText(3600.0 * 2 + 60.0 * 7), QStringLiteral("2 h 07 min"));
        // Work, not cells: one cell of four done, but it was 90 % of the work.
        s.doneWork = 90.0;
        QCOMPARE(s.fraction(), 0.9);
        // Without estimates the share of cells is all there is.
        s.totalWork = 0.0;
        s.doneWork = 0.0;
        QCOMPARE(s.fraction(), 0.25);
    }

    void aRealSweepNamesItsRunningCellAndWeighsWork() {
        kw::MainWindow window(*registry_);
        QVERIFY(window.openPath(kwtest::pendulumSession()));
        kw::ModelSetupPanel* setup = window.modelSetupPanel();
        setup->setSweepBases({QStringLiteral("monomial")});
        setup->setSweepModels({QStringLiteral("linear")});
        setup->setSweepDegrees(1, 4);

        // The guard's estimates for these cells, as the runner will ask them.
        koopman::SweepRequest request = setup->sweepRequest();
        request.jobs = window.jobRunner()->sweepThreads();
        const std::vector<koopman::PlannedCell> planned =
            koopman::planSweep(window.sessionPanel()->session(), request, registry_->lookup());
        std::map<std::string, double> work;
        double total = 0.0;
        for (const koopman::PlannedCell& p : planned) {
            QVERIFY2(p.refusal.empty(), p.refusal.c_str());
            work[p.cell.label()] = p.work;
            total += p.work;
        }
        QCOMPARE(int(planned.size()), 5); // ρ = 1…4 and the SSM
        // Cells of very different sizes: counting cells would misreport the progress.
        double largest = 0.0, smallest = total;
        for (const auto& [label, w] : work) {
            largest = std::max(largest, w);
            smallest = std::min(smallest, w);
        }
        QVERIFY2(largest > 0.5 * total, "ρ = 4 is most of the work");

        std::vector<Seen> seen;
        connect(window.jobRunner(), &kw::JobRunner::sweepStatus, this,
                [&](quint64, std::shared_ptr<const koopman::SweepStatus> status) {
                    // The window's own slot ran first (connected first).
                    seen.push_back({*status, window.statusText(), window.progressBar()->value(),
                                    window.progressBar()->maximum()});
                });
        QSignalSpy finished(&window, &kw::MainWindow::jobFinished);
        window.runSweep();
        QVERIFY(finished.wait(300000));

        // A start for each fit (a cell's refit and hold-out fit run as two tasks), a finish
        // for each cell.
        QCOMPARE(int(seen.size()), 3 * int(planned.size()));
        double doneWork = 0.0;
        bool workNotCount = false;
        for (const Seen& e : seen) {
            QCOMPARE(e.status.total, int(planned.size()));
            KW_EXPECT_NEAR(e.status.totalWork, total, 1e-12);
            QVERIFY2(e.line.contains(QStringLiteral("elapsed")), qPrintable(e.line));
            if (e.status.finished.empty()) {
                // A start: the line names the cell that runs now.
                QVERIFY(!e.status.running.empty());
                QVERIFY2(e.line.contains(QStringLiteral("running ") +
                                         QString::fromStdString(e.status.running.front())),
                         qPrintable(e.line));
                continue;
            }
            doneWork += work.at(e.status.finished);
            KW_EXPECT_NEAR(e.status.doneWork, doneWork, 1e-12);
            QCOMPARE(e.barMaximum, kw::MainWindow::kProgressSteps);
            QCOMPARE(e.bar, int(std::lround(kw::MainWindow::kProgressSteps * doneWork / total)));
            const double byCount = double(e.status.done) / double(e.status.total);
            workNotCount = workNotCount || std::abs(doneWork / total - byCount) > 0.1;
            if (e.status.done < e.status.total) // the time left, from the work done so far
                QVERIFY2(e.line.contains(QStringLiteral(" left")), qPrintable(e.line));
        }
        QVERIFY2(workNotCount, "the bar moved by cells, not by estimated work");
        // Largest first: the first cell to start is the largest.
        QCOMPARE(work.at(seen.front().status.running.front()), largest);
        QVERIFY(!window.sweepFeedback()->isRunning()); // the clock stopped with the sweep
        QVERIFY2(window.statusText().startsWith(QStringLiteral("Sweep finished")),
                 qPrintable(window.statusText()));
    }
};

QTEST_MAIN(SweepFeedbackTest)
#include "SweepFeedbackTest.moc"
