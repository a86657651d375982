// The window on a laptop screen (issue 13 item 9), offscreen at 1366x690 (a 1366x768 screen
// less its panel and title bar), after a sweep of the demo session:
// - the window keeps that size: nothing in it needs more (its minimum size fits);
// - the Results table shows at least eight whole rows;
// - no group box is clipped: each is at least as large as its contents need, and every
//   widget in it lies inside it;
// - the Session dock's runs table shows every column at its header's width;
// - a long message does not resize the window;
// - the export folder is remembered between runs (QSettings);
// - the Analysis tab's pole plot keeps its whole legend and the mode table's headers are
//   readable (each at least its text's width, the table scrolling when they do not fit);
// and a screenshot of the whole window is written at that size.
#include "gui/DialogFolders.h"
#include "gui/MainWindow.h"
#include "gui/Screenshots.h"
#include "gui/panels/AnalysisPanel.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "gui/panels/SessionPanel.h"
#include "registry/PluginRegistry.h"

#include "GuiFixture.h"
#include "TestSupport.h"

#include <QDockWidget>
#include <QGroupBox>
#include <QHeaderView>
#include <QImage>
#include <QScrollBar>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTabWidget>
#include <QTableView>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <qcustomplot.h>

#include <cmath>
#include <set>

namespace {

constexpr QSize kLaptop(1366, 690);

// What a widget's ancestors leave of it on screen, in its own coordinates.
QRect visibleRect(const QWidget* w) {
    return w->visibleRegion().boundingRect();
}

} // namespace

class LaptopLayoutTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::unique_ptr<kw::MainWindow> window_;

private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().clear(); // the first start, not a layout saved by another test
        registry_ =
            std::make_unique<kw::PluginRegistry>(QStringList{QStringLiteral(KW_PLUGIN_DIR)});
        registry_->load();
        window_ = std::make_unique<kw::MainWindow>(*registry_);
        window_->resize(kLaptop);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QVERIFY(window_->openPath(QStringLiteral(KW_DEMO_SESSION)));
        QApplication::processEvents();
        QVERIFY(kwtest::runSweep(*window_, {QStringLiteral("monomial"), QStringLiteral("fourier")},
                                 {QStringLiteral("linear"), QStringLiteral("bilinear")}, 1, 2));
        QCOMPARE(window_->resultsPanel()->rowCount(), 9); // 2 × 2 × 2 cells and the SSM
        QApplication::processEvents();
    }

    void theWindowKeepsTheLaptopSize() {
        QCOMPARE(window_->size(), kLaptop);
        QVERIFY2(window_->minimumSizeHint().width() <= kLaptop.width() &&
                     window_->minimumSizeHint().height() <= kLaptop.height(),
                 qPrintable(QStringLiteral("minimum %1x%2")
                                .arg(window_->minimumSizeHint().width())
                                .arg(window_->minimumSizeHint().height())));
    }

    void theResultsTableShowsEightRows() {
        const QTableView* view = window_->resultsPanel()->view();
        const QRect viewport = view->viewport()->rect();
        int whole = 0;
        for (int r = 0; r < view->model()->rowCount(); ++r)
            if (viewport.contains(view->visualRect(view->model()->index(r, 0))))
                ++whole;
        QVERIFY2(
            whole >= 8,
            qPrintable(QStringLiteral("%1 whole rows in %2 px").arg(whole).arg(viewport.height())));
        // And no column is cut: the table needs no horizontal scrolling at this width.
        QCOMPARE(view->horizontalScrollBar()->maximum(), 0);
    }

    void noGroupBoxIsClipped() {
        const QList<QGroupBox*> boxes = window_->findChildren<QGroupBox*>();
        int checked = 0;
        for (const QGroupBox* box : boxes) {
            if (!box->isVisibleTo(window_.get()))
                continue;
            const QString name = box->title();
            QVERIFY2(box->height() >= box->minimumSizeHint().height() &&
                         box->width() >= box->minimumSizeHint().width(),
                     qPrintable(QStringLiteral("%1: %2x%3 < %4x%5")
                                    .arg(name)
                                    .arg(box->width())
                                    .arg(box->height())
                                    .arg(box->minimumSizeHint().width())
                                    .arg(box->minimumSizeHint().height())));
            for (const QWidget* child : box->findChildren<QWidget*>(Qt::FindDirectChildrenOnly))
                if (child->isVisibleTo(box))
                    QVERIFY2(
                        box->rect().contains(child->geometry()),
                        qPrintable(
                            QStringLiteral("%1: %2 sticks out").arg(name, child->objectName())));
            ++checked;
        }
        QVERIFY(checked >= 1); // the sweep box at least
    }

    void theSessionDockShowsEveryColumn() {
        const auto* table =
            window_->sessionPanel()->findChild<QTableWidget*>(QStringLiteral("runsTable"));
        QVERIFY(table);
        const QHeaderView* header = table->horizontalHeader();
        for (int c = 0; c < table->columnCount(); ++c)
            QVERIFY2(header->sectionSize(c) >= header->sectionSizeHint(c),
                     qPrintable(QStringLiteral("column %1 (%2): %3 < %4 px")
                                    .arg(c)
                                    .arg(table->horizontalHeaderItem(c)->text())
                                    .arg(header->sectionSize(c))
                                    .arg(header->sectionSizeHint(c))));
        QCOMPARE(table->horizontalScrollBar()->maximum(), 0);
        QVERIFY(!visibleRect(table).isEmpty());
    }

    void theRawPlotIsReadable() {
        // Under Xvfb the Session dock's raw plot was cramped: tick labels ran into each other
        // and the legend was cut at the dock's edge.
        QCustomPlot* plot = window_->sessionPanel()->rawPlot();
        plot->replot();
        QVERIFY(plot->height() >= kw::SessionPanel::kRawPlotMinimumHeight);
        QCOMPARE(plot->axisRectCount(), 2);
        for (int r = 0; r < plot->axisRectCount(); ++r)
            for (QCPAxis* axis : {plot->axisRect(r)->axis(QCPAxis::atBottom), plot->axisRect(r)->axis(QCPAxis::atLeft)}) {
                const QFontMetrics metrics(axis->tickLabelFont());
                const QVector<double> ticks = axis->tickVector();
                const QVector<QString> labels = axis->tickVectorLabels();
                QVERIFY(ticks.size() >= 2);
                QVERIFY(ticks.size() <= kw::SessionPanel::kRawPlotTicks + 2);
                for (int i = 1; i < ticks.size(); ++i) {
                    const double gap = std::abs(axis->coordToPixel(ticks[i]) - axis->coordToPixel(ticks[i - 1]));
                    const double need = axis->orientation() == Qt::Horizontal
                                            ? (metrics.horizontalAdvance(labels[i]) + metrics.horizontalAdvance(labels[i - 1])) / 2.0
                                            : metrics.height();
                    QVERIFY2(gap > need, qPrintable(QStringLiteral("panel %1: '%2' and '%3' %4 px apart, need %5")
                                                        .arg(r).arg(labels[i - 1], labels[i]).arg(gap).arg(need)));
                }
            }
        QVERIFY(plot->legend->visible());
        // One legend for both panels: every line its own colour (duty and angle were both blue).
        std::set<QRgb> colours;
        for (int g = 0; g < plot->graphCount(); ++g)
            colours.insert(plot->graph(g)->pen().color().rgb());
        QCOMPARE(int(colours.size()), plot->graphCount());
        QVERIFY2(plot->legend->outerRect().width() >= plot->legend->minimumOuterSizeHint().width(),
                 qPrintable(QStringLiteral("legend %1 px of %2").arg(plot->legend->outerRect().width())
                                .arg(plot->legend->minimumOuterSizeHint().width())));
        QVERIFY(plot->rect().contains(plot->legend->outerRect()));
    }

    void aLongMessageKeepsTheWindowSize() {
        const QSize before = window_->size();
        QVERIFY(!window_->openPath(QStringLiteral("/no/such/") + QString(800, QLatin1Char('y'))));
        QApplication::processEvents();
        QCOMPARE(window_->size(), before);
    }

    void theExportFolderIsRemembered() {
        QTemporaryDir dir;
        using kw::dialogFolders::Kind;
        kw::dialogFolders::remember(Kind::Export, dir.filePath(QStringLiteral("figure.png")));
        QCOMPARE(kw::dialogFolders::startPath(Kind::Export, QStringLiteral("results.csv")),
                 QDir(dir.path()).filePath(QStringLiteral("results.csv")));
        // Workspaces have their own folder; a cancelled dialog changes nothing.
        QVERIFY(kw::dialogFolders::startPath(Kind::Workspace) != dir.path());
        kw::dialogFolders::remember(Kind::Export, QString());
        QCOMPARE(kw::dialogFolders::startPath(Kind::Export), dir.path());
    }

    void theAnalysisTabIsReadable() {
        // Under Xvfb at this size the pole plot's legend read "un / eigenv / outside the" (the
        // KBM on Fourier features of degree 2: eigenvalues inside and outside the circle, so
        // three entries) and the mode table's columns were clipped. The sweep kept no model of
        // that cell (it diverged): selecting it refits it first.
        kw::ResultsPanel* results = window_->resultsPanel();
        int row = -1;
        for (int r = 0; r < results->rowCount(); ++r) {
            const kw::ResultEntry& e = results->entry(r);
            if (e.cell && e.cell->basis == "fourier" && e.cell->model == "bilinear" &&
                e.cell->degree == 2)
                row = r;
        }
        QVERIFY(row >= 0);
        kw::AnalysisPanel* analysis = window_->analysisPanel();
        window_->plotsPanel()->tabs()->setCurrentWidget(analysis);
        analysis->tabs()->setCurrentIndex(0);
        results->selectRow(row);
        QTRY_VERIFY_WITH_TIMEOUT(results->entry(row).outcome->model, 60000);
        QTRY_VERIFY_WITH_TIMEOUT(analysis->subject() == results->entry(row).outcome.get(), 10000);
        if (analysis->pending()) {
            QSignalSpy shown(analysis, &kw::AnalysisPanel::analysisShown);
            QVERIFY(shown.wait(60000));
        }
        QApplication::processEvents();
        QCOMPARE(window_->size(), kLaptop);
        QCustomPlot* poles = analysis->findChild<QCustomPlot*>(QStringLiteral("polePlot"));
        QVERIFY(poles);
        poles->replot();
        QVERIFY(poles->legend->visible());
        // The unit circle, the eigenvalues inside it and those outside (a grid of two
        // columns: its cells may be empty).
        int entries = 0;
        for (int i = 0; i < poles->legend->itemCount(); ++i)
            entries += poles->legend->item(i) != nullptr;
        QCOMPARE(entries, 3);
        QVERIFY2(poles->legend->outerRect().width() >= poles->legend->minimumOuterSizeHint().width(),
                 qPrintable(QStringLiteral("legend %1 px of %2")
                                .arg(poles->legend->outerRect().width())
                                .arg(poles->legend->minimumOuterSizeHint().width())));
        QVERIFY(poles->rect().contains(poles->legend->outerRect()));
        // Every legend entry's text fits the entry.
        for (int i = 0; i < poles->legend->itemCount(); ++i) {
            auto* item = qobject_cast<QCPPlottableLegendItem*>(poles->legend->item(i));
            if (!item)
                continue;
            const QFontMetrics metrics(item->font());
            QVERIFY2(item->rect().width() >= metrics.horizontalAdvance(item->plottable()->name()),
                     qPrintable(item->plottable()->name()));
            QVERIFY(poles->rect().contains(item->rect()));
        }
        const QTableWidget* modes = analysis->modeTable();
        QVERIFY(modes->rowCount() > 0);
        const QHeaderView* header = modes->horizontalHeader();
        const QFontMetrics metrics(header->font());
        for (int c = 0; c < modes->columnCount(); ++c) {
            const QString text = modes->horizontalHeaderItem(c)->text();
            QVERIFY2(header->sectionSize(c) >= metrics.horizontalAdvance(text),
                     qPrintable(QStringLiteral("column %1 (%2): %3 px").arg(c).arg(text).arg(header->sectionSize(c))));
        }
        // The columns fit the table, or the table scrolls to the ones that do not.
        const int columns = header->length();
        QVERIFY2(columns <= modes->viewport()->width() || modes->horizontalScrollBar()->maximum() > 0,
                 qPrintable(QStringLiteral("%1 px of columns in %2 px").arg(columns).arg(modes->viewport()->width())));
        QVERIFY(!visibleRect(modes).isEmpty());
        window_->plotsPanel()->tabs()->setCurrentIndex(0);
    }

    void aScreenshotIsTakenAtTheLaptopSize() {
        QTemporaryDir dir;
        QCOMPARE(kw::saveWindowScreenshots(*window_, dir.path()), QString());
        const QImage shot(dir.filePath(QStringLiteral("window.png")));
        QCOMPARE(shot.size(), kLaptop);
        QCOMPARE(window_->size(), kLaptop); // taking it did not resize the window
    }

    void cleanupTestCase() { window_.reset(); }
};

QTEST_MAIN(LaptopLayoutTest)
#include "LaptopLayoutTest.moc"
