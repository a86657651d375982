// One selection for the whole window, offscreen: a results row selected shows its cell in
// the traces, the analysis and the bar charts' highlight; a click on a bar selects its row;
// two selected rows overlay their traces; one cell's modeling and prediction runs stand side
// by side.
#include "gui/MainWindow.h"
#include "gui/panels/AnalysisPanel.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "gui/panels/TraceView.h"
#include "gui/plots/TraceFigure.h"
#include "registry/PluginRegistry.h"
#include "report/NrmseBarChart.h"

#include "GuiFixture.h"

#include <QSignalSpy>
#include <QTabWidget>
#include <QTableView>
#include <QtTest>
#include <qcustomplot.h>

#include <set>

class CellSelectionTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::unique_ptr<kw::MainWindow> window_;

    kw::PlotsPanel* plots() const { return window_->plotsPanel(); }
    kw::ResultsPanel* results() const { return window_->resultsPanel(); }

    bool waitForTraces() {
        QSignalSpy spy(plots(), &kw::PlotsPanel::tracesShown);
        return spy.wait(60000);
    }

    /// The rows of two best cells of the last sweep with kept models (not the SSM), of two
    /// different models (a KLM on monomials and one on Hermite polynomials of degree 1 span
    /// the same functions: their free runs are the same).
    std::vector<int> twoBestRows() const {
        std::vector<int> rows;
        for (int r = 0; r < results()->rowCount() && rows.size() < 2; ++r) {
            const kw::ResultEntry& e = results()->entry(r);
            if (e.cell && e.cell->best && !e.cell->baseline && e.outcome->model &&
                (rows.empty() || results()->entry(rows.front()).cell->model != e.cell->model))
                rows.push_back(r);
        }
        return rows;
    }

private slots:
    void initTestCase() {
        registry_ = kwtest::loadPlugins();
        window_ = kwtest::openWindow(*registry_);
        QVERIFY(window_);
        QVERIFY(kwtest::runSweep(*window_, {QStringLiteral("monomial"), QStringLiteral("hermite")},
                                 {QStringLiteral("linear"), QStringLiteral("nonlinear")}, 1, 2));
        QVERIFY(twoBestRows().size() == 2);
        if (plots()->tracesPending())
            QVERIFY(waitForTraces());
    }

    void aSelectedRowIsShownEverywhere() {
        const int row = twoBestRows().back();
        const kw::ResultEntry& e = results()->entry(row);
        results()->selectRow(row);
        QVERIFY(waitForTraces());
        // Traces: this cell's, named in the title and the legend.
        kw::TraceView* traces = plots()->traceView();
        QCOMPARE(traces->cellCount(), 1);
        const QString name = kw::cellDisplayName(*e.cell);
        auto* title =
            qobject_cast<QCPTextElement*>(plots()->tracePlot()->plotLayout()->element(0, 0));
        QVERIFY(title);
        QCOMPARE(title->text(), name);
        QCOMPARE(plots()->tracePlot()->graph(1)->name(), name);
        QCOMPARE(
            traces->traces(koopman::PartRole::Test)->title.contains(QStringLiteral("test NRMSE")),
            true);
        // Analysis: the same fit (analysed when its tab is shown).
        QCOMPARE(window_->analysisPanel()->subject(), e.outcome.get());
        plots()->tabs()->setCurrentWidget(window_->analysisPanel());
        if (window_->analysisPanel()->pending()) {
            QSignalSpy analysed(window_->analysisPanel(), &kw::AnalysisPanel::analysisShown);
            QVERIFY(analysed.wait(60000));
        }
        QVERIFY(window_->analysisPanel()->current());
        QCOMPARE(window_->analysisPanel()->subject(), e.outcome.get());
        // Bar charts: its bar highlighted, on both.
        QCOMPARE(plots()->highlightedCells(), std::vector<const koopman::SweepCell*>{e.cell});
        int bands = 0;
        for (QCustomPlot* bars : {plots()->modelingBars(), plots()->predictionBars()})
            for (int i = 0; i < bars->itemCount(); ++i)
                if (auto* band = qobject_cast<QCPItemRect*>(bars->item(i))) {
                    const auto place = kw::nrmseBarPlace(*results()->lastSweep(), *e.cell);
                    QVERIFY(place);
                    QCOMPARE((band->topLeft->coords().x() + band->bottomRight->coords().x()) / 2,
                             place->key);
                    ++bands;
                }
        QCOMPARE(bands, 2);
    }

    void aClickOnABarSelectsItsRow() {
        const std::vector<int> rows = twoBestRows();
        results()->selectRow(rows.back());
        const kw::ResultEntry& target = results()->entry(rows.front());
        QVERIFY(results()->selected() != &target);
        QCustomPlot* bars = plots()->predictionBars();
        plots()->tabs()->setCurrentWidget(bars);
        QTest::qWait(50);
        bars->replot();
        const auto place = kw::nrmseBarPlace(*results()->lastSweep(), *target.cell);
        QVERIFY(place);
        QCPAxisRect* rect = bars->axisRect(0);
        const QPoint at(int(rect->axis(QCPAxis::atBottom)->coordToPixel(place->key)),
                        rect->center().y());
        QVERIFY(rect->rect().contains(at));
        QTest::mouseClick(bars, Qt::LeftButton, Qt::NoModifier, at);
        QCOMPARE(results()->selected(), &target);
        QCOMPARE(results()->selectedEntries().size(), std::size_t(1));
        QCOMPARE(plots()->highlightedCells(), std::vector<const koopman::SweepCell*>{target.cell});
        QVERIFY(bars->selectedPlottables().isEmpty()); // the band marks the cell, not QCP's selection
        // Between two groups of bars there is no cell: the selection stays.
        const QPoint between(int(rect->axis(QCPAxis::atBottom)->coordToPixel(1.5)),
                             rect->center().y());
        QTest::mouseClick(bars, Qt::LeftButton, Qt::NoModifier, between);
        QCOMPARE(results()->selected(), &target);
        plots()->tabs()->setCurrentIndex(0);
        if (plots()->tracesPending())
            QVERIFY(waitForTraces());
    }

    void twoSelectedRowsOverlayTheirTraces() {
        const std::vector<int> rows = twoBestRows();
        results()->selectRows(rows);
        QVERIFY(waitForTraces());
        QCOMPARE(results()->selectedEntries().size(), std::size_t(2));
        kw::TraceView* traces = plots()->traceView();
        QCOMPARE(traces->cellCount(), 2);
        QCustomPlot* plot = plots()->tracePlot();
        // Side by side (modeling | prediction), one output: per panel the measured trace and
        // one line per cell.
        const int outputs = int(traces->traces(koopman::PartRole::Test)->measured.size());
        QCOMPARE(outputs, 1);
        QCOMPARE(plot->axisRectCount(), 2 * outputs);
        QCOMPARE(plot->graphCount(), 2 * outputs * (1 + 2));
        // The legend names each cell (model / basis / degree), in its own colour.
        std::set<QString> names;
        std::set<QRgb> colours;
        for (int i = 0; i < plot->legend->itemCount(); ++i)
            if (auto* item = qobject_cast<QCPPlottableLegendItem*>(plot->legend->item(i))) {
                names.insert(item->plottable()->name());
                colours.insert(item->plottable()->pen().color().rgb());
            }
        for (const int r : rows)
            QVERIFY(names.count(kw::cellDisplayName(*results()->entry(r).cell)));
        QVERIFY(names.count(QStringLiteral("measured")));
        // Long names wrap into rows: the legend is never cut at the plot's edge.
        plot->replot();
        QVERIFY(plot->legend->outerRect().width() >= plot->legend->minimumOuterSizeHint().width());
        QCOMPARE(int(colours.size()), 3);
        // Each cell's line is that cell's own free run.
        for (int k = 0; k < 2; ++k) {
            const kw::TraceSet* set = traces->traces(koopman::PartRole::Test, k);
            QVERIFY(set);
            QCPGraph* line = nullptr;
            for (int g = 0; g < plot->graphCount(); ++g)
                if (plot->graph(g)->name() ==
                        kw::cellDisplayName(*results()->entry(rows[std::size_t(k)]).cell) &&
                    plot->graph(g)->keyAxis()->axisRect() == plot->axisRect(1))
                    line = plot->graph(g);
            QVERIFY(line);
            QCOMPARE(line->dataCount(), set->time.size());
            for (int i = 0; i < set->time.size(); i += 97)
                if (std::isfinite(set->predicted[0][i]))
                    QCOMPARE((line->data()->constBegin() + i)->value, set->predicted[0][i]);
        }
        // The two cells' free runs differ (they are different models).
        double differ = 0.0;
        const auto& a = traces->traces(koopman::PartRole::Test, 0)->predicted[0];
        const auto& b = traces->traces(koopman::PartRole::Test, 1)->predicted[0];
        for (int i = 0; i < a.size(); ++i)
            if (std::isfinite(a[i]) && std::isfinite(b[i]))
                differ = std::max(differ, std::abs(a[i] - b[i]));
        QVERIFY2(differ > 0.0, qPrintable(kw::cellDisplayName(*results()->entry(rows[0]).cell) +
                                          QStringLiteral(" vs ") +
                                          kw::cellDisplayName(*results()->entry(rows[1]).cell)));
        // Both bars highlighted.
        QCOMPARE(plots()->highlightedCells().size(), std::size_t(2));
    }

    void modelingAndPredictionStandSideBySide() {
        const int row = twoBestRows().front();
        results()->selectRow(row);
        QVERIFY(waitForTraces());
        kw::TraceView* traces = plots()->traceView();
        QCOMPARE(traces->layoutMode(), kw::TraceView::Layout::SideBySide);
        QCustomPlot* plot = plots()->tracePlot();
        plot->replot();
        QCOMPARE(plot->axisRectCount(), 2);
        QCPAxisRect* left = plot->axisRect(0);
        QCPAxisRect* right = plot->axisRect(1);
        // Left the modeling run, right the prediction run, at the same height.
        QVERIFY(left->rect().right() < right->rect().left());
        QCOMPARE(left->rect().top(), right->rect().top());
        const kw::TraceSet* train = traces->traces(koopman::PartRole::Train);
        const kw::TraceSet* test = traces->traces(koopman::PartRole::Test);
        QVERIFY(train && test);
        QCOMPARE(left->axis(QCPAxis::atBottom)->range().upper, train->time.back());
        QCOMPARE(right->axis(QCPAxis::atBottom)->range().upper, test->time.back());
        QCOMPARE(plot->graphCount(), 4);
        QCOMPARE(plot->graph(0)->dataCount(), train->time.size());
        QCOMPARE(plot->graph(2)->dataCount(), test->time.size());
        // One role alone is one column again.
        plots()->setTraceRole(koopman::PartRole::Test);
        QVERIFY(waitForTraces());
        QCOMPARE(plot->axisRectCount(), 1);
        QCOMPARE(plot->graphCount(), 2);
        QVERIFY(!traces->traces(koopman::PartRole::Train));
        traces->setLayoutMode(kw::TraceView::Layout::SideBySide);
        QVERIFY(waitForTraces());
    }
};

QTEST_MAIN(CellSelectionTest)
#include "CellSelectionTest.moc"
