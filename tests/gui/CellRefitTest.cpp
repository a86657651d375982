// Any two sweep cells compared, offscreen: a sweep keeps only its best cells' models, so a
// selected cell without one is refit off the GUI thread ("Refitting …" meanwhile), drawn with
// the other selected cell, and kept with its row; a newer selection supersedes the refit.
#include "gui/CellRefitter.h"
#include "gui/MainWindow.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "gui/panels/SessionPanel.h"
#include "gui/panels/TraceView.h"
#include "gui/plots/TraceFigure.h"
#include "registry/PluginRegistry.h"
#include "report/TracePlot.h"

#include "GuiFixture.h"

#include <QSignalSpy>
#include <QtTest>
#include <qcustomplot.h>

#include <cmath>
#include <set>

class CellRefitTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::unique_ptr<kw::MainWindow> window_;

    kw::PlotsPanel* plots() const { return window_->plotsPanel(); }
    kw::ResultsPanel* results() const { return window_->resultsPanel(); }
    kw::CellRefitter* refitter() const { return window_->findChild<kw::CellRefitter*>(); }

    bool waitForTraces() {
        QSignalSpy spy(plots(), &kw::PlotsPanel::tracesShown);
        return spy.wait(60000);
    }

    QString plotTitle() const {
        auto* title =
            qobject_cast<QCPTextElement*>(plots()->tracePlot()->plotLayout()->element(0, 0));
        return title ? title->text() : QString();
    }

    /// Rows of the Koopman cells of the sweep: the best one and those the sweep kept no
    /// model of.
    int bestRow() const {
        for (int r = 0; r < results()->rowCount(); ++r) {
            const kw::ResultEntry& e = results()->entry(r);
            if (e.cell && e.cell->best && !e.cell->baseline && e.outcome->model)
                return r;
        }
        return -1;
    }
    std::vector<int> modelLessRows() const {
        std::vector<int> rows;
        for (int r = 0; r < results()->rowCount(); ++r) {
            const kw::ResultEntry& e = results()->entry(r);
            if (e.cell && !e.cell->baseline && !e.outcome->model &&
                e.cell->outcome.status == koopman::FitStatus::Ok)
                rows.push_back(r);
        }
        return rows;
    }

private slots:
    void initTestCase() {
        registry_ = kwtest::loadPlugins();
        window_ = kwtest::openWindow(*registry_);
        QVERIFY(window_);
        QVERIFY(kwtest::runSweep(*window_, {QStringLiteral("monomial")},
                                 {QStringLiteral("linear")}, 1, 3));
        if (plots()->tracesPending())
            QVERIFY(waitForTraces());
        QVERIFY(refitter());
        QVERIFY(bestRow() >= 0);
        // Three degrees, one best: two cells ran and kept no model.
        QCOMPARE(modelLessRows().size(), std::size_t(2));
    }

    void aNonBestCellIsRefitAndComparedWithTheBest() {
        const int other = modelLessRows().front();
        const int best = bestRow();
        results()->selectRows({other, best});
        // At once: the refit runs off the GUI thread, and the plot says so.
        QVERIFY(refitter()->isBusy());
        QVERIFY2(plotTitle().startsWith(QStringLiteral("Refitting ")), qPrintable(plotTitle()));
        QVERIFY(plotTitle().contains(kw::cellDisplayName(*results()->entry(other).cell)));
        QVERIFY(waitForTraces());

        kw::TraceView* traces = plots()->traceView();
        QCOMPARE(traces->cellCount(), 2);
        QCustomPlot* plot = plots()->tracePlot();
        // Side by side, one output: per panel the measured trace and one line per cell.
        const int outputs = int(traces->traces(koopman::PartRole::Test)->measured.size());
        QCOMPARE(plot->axisRectCount(), 2 * outputs);
        QCOMPARE(plot->graphCount(), 2 * outputs * (1 + 2));
        std::set<QString> names;
        for (int i = 0; i < plot->legend->itemCount(); ++i)
            if (auto* item = qobject_cast<QCPPlottableLegendItem*>(plot->legend->item(i)))
                names.insert(item->plottable()->name());
        QVERIFY(names.count(QStringLiteral("measured")));
        for (const int r : {other, best})
            QVERIFY2(names.count(kw::cellDisplayName(*results()->entry(r).cell)),
                     qPrintable(kw::cellDisplayName(*results()->entry(r).cell)));

        // The refit model is kept with its row; the row's numbers stay the sweep's.
        const kw::ResultEntry& refit = results()->entry(other);
        QVERIFY(refit.outcome->model);
        QCOMPARE(*refit.outcome->test.nrmse, *refit.cell->outcome.test.nrmse);

        // Its traces are those of a direct fit of the cell's config.
        const auto session = window_->sessionPanel()->sharedSession();
        const koopman::FitOutcome direct = koopman::runFit(
            *session, kw::CellRefitter::requestOf(*refit.cell, results()->lastSweep()->request),
            registry_->lookup());
        QVERIFY(direct.model);
        koopman::SweepCell directCell = *refit.cell;
        directCell.outcome = direct;
        const std::vector<const kw::ResultEntry*> shown = results()->selectedEntries();
        const int k = shown[0] == &refit ? 0 : 1;
        QCOMPARE(shown[std::size_t(k)], &refit);
        for (const koopman::PartRole role : {koopman::PartRole::Train, koopman::PartRole::Test}) {
            const kw::TraceSet expected = kw::computeTraces(directCell, *session, role);
            const kw::TraceSet* drawn = traces->traces(role, k);
            QVERIFY(drawn);
            QCOMPARE(drawn->time.size(), expected.time.size());
            int compared = 0;
            for (int i = 0; i < expected.time.size(); i += 53)
                if (std::isfinite(expected.predicted[0][i])) {
                    QVERIFY(kwtest::near(drawn->predicted[0][i], expected.predicted[0][i], 1e-9));
                    ++compared;
                }
            QVERIFY(compared > 5);
        }
        // And they differ from the best cell's (another degree).
        double differ = 0.0;
        const auto& a = traces->traces(koopman::PartRole::Test, 0)->predicted[0];
        const auto& b = traces->traces(koopman::PartRole::Test, 1)->predicted[0];
        for (int i = 0; i < a.size(); ++i)
            if (std::isfinite(a[i]) && std::isfinite(b[i]))
                differ = std::max(differ, std::abs(a[i] - b[i]));
        QVERIFY(differ > 0.0);
    }

    void aRefitCellIsShownAtOnceTheNextTime() {
        const int other = modelLessRows().empty() ? -1 : modelLessRows().front();
        QVERIFY(other >= 0);
        results()->selectRow(bestRow());
        QVERIFY(waitForTraces());
        // The first test refit the row that was model-less then; find it again.
        int cached = -1;
        for (int r = 0; r < results()->rowCount(); ++r) {
            const kw::ResultEntry& e = results()->entry(r);
            if (e.cell && !e.cell->best && !e.cell->baseline && e.outcome->model)
                cached = r;
        }
        QVERIFY(cached >= 0);
        results()->selectRow(cached);
        QVERIFY(!refitter()->isBusy());
        QVERIFY(plots()->tracesPending()); // straight to the traces, no refit
        QVERIFY(waitForTraces());
        QCOMPARE(plotTitle(), kw::cellDisplayName(*results()->entry(cached).cell));
    }

    void aNewerSelectionSupersedesTheRefit() {
        const std::vector<int> left = modelLessRows();
        QCOMPARE(left.size(), std::size_t(1));
        const int pending = left.front();
        results()->selectRow(pending);
        QVERIFY(refitter()->isBusy());
        const int best = bestRow();
        results()->selectRow(best);
        QVERIFY(!refitter()->isBusy());
        QVERIFY(waitForTraces());
        // Let the superseded refit return: it must neither draw nor be kept.
        refitter()->waitForDone();
        QTest::qWait(100);
        QCOMPARE(plotTitle(), kw::cellDisplayName(*results()->entry(best).cell));
        QCOMPARE(plots()->traceView()->cellCount(), 1);
        QVERIFY(!results()->entry(pending).outcome->model);
        QVERIFY(!plots()->tracesPending());
    }
};

QTEST_MAIN(CellRefitTest)
#include "CellRefitTest.moc"
