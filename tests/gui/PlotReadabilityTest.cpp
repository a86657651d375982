// The plots a researcher reads (issue 13, item 5): a diverged model does not flatten the
// measured trace, its "diverged here" mark and every curve stay clear of the legend, the
// NRMSE-over-ρ figure tells 15 lines apart on a log axis with whole-number ρ, a refused fit
// leaves no stale figure behind, and a PNG exports at a chosen DPI.
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "gui/plots/DegreePlot.h"
#include "gui/plots/PlotExport.h"
#include "report/TracePlot.h"

#include "koopman/evaluation/Sweep.h"

#include <QImage>
#include <QLabel>
#include <QTemporaryDir>
#include <QSettings>
#include <QStandardPaths>
#include <QtTest>
#include <qcustomplot.h>

#include <cmath>
#include <set>
#include <utility>

namespace {

kw::TraceSet divergingTraces() {
    kw::TraceSet t;
    t.title = "KNM (monomial, ρ = 4, d = 1): test diverged";
    t.modelName = "KNM";
    t.axisLabels = {"angle (deg)"};
    t.measured.resize(1);
    t.predicted.resize(1);
    for (int k = 0; k < 400; ++k) {
        t.time << 0.1 * k;
        t.measured[0] << 40.0 + 30.0 * std::sin(0.05 * k);
        // The free run blows up after 30 s and stops (NaN) at 35 s.
        t.predicted[0] << (k < 300 ? 40.0 + 29.0 * std::sin(0.05 * k)
                                   : k < 350 ? -700000.0 * (k - 299) / 50.0 : std::nan(""));
    }
    t.diverged = true;
    t.divergedAtTime = 35.0;
    return t;
}

} // namespace

class PlotReadabilityTest : public QObject {
    Q_OBJECT

private slots:
    void divergedModelDoesNotFlattenTheMeasurement() {
        const kw::TraceSet t = divergingTraces();
        QCustomPlot plot;
        plot.resize(900, 500);
        kw::fillTracePlot(&plot, t);
        plot.replot();
        const QCPRange range = plot.axisRect(0)->axis(QCPAxis::atLeft)->range();
        // Measured: 10 … 70 deg. The axis may reach one measured span (60) beyond it, no more.
        QVERIFY2(range.lower >= 10.0 - 60.0 - 1e-9, qPrintable(QString::number(range.lower)));
        QVERIFY(range.upper <= 70.0 + 60.0 + 1e-9);
        QVERIFY(range.lower <= 10.0 && range.upper >= 70.0);
        // And the x axis is the time axis, not stretched by anything.
        QCOMPARE(plot.axisRect(0)->axis(QCPAxis::atBottom)->range().upper, 39.9);
    }

    void legendSitsBesideTheDataAndTheDivergenceMark() {
        QCustomPlot plot;
        plot.resize(900, 500);
        kw::fillTracePlot(&plot, divergingTraces());
        plot.replot();
        QVERIFY(plot.legend->visible());
        const QRect legend = plot.legend->outerRect();
        for (QCPAxisRect* rect : plot.axisRects())
            QVERIFY2(!legend.intersects(rect->rect()), "the legend overlaps a data area");
        QCPItemText* mark = nullptr;
        for (int i = 0; i < plot.itemCount(); ++i)
            if (auto* text = qobject_cast<QCPItemText*>(plot.item(i)))
                mark = text;
        QVERIFY(mark);
        QCOMPARE(mark->text(), QString("model diverged here"));
        const QPointF at = mark->position->pixelPosition();
        QVERIFY(plot.axisRect(0)->rect().contains(at.toPoint()));
        QVERIFY(!legend.contains(at.toPoint()));
    }

    void degreePlotTellsFifteenLinesApart() {
        koopman::SweepResult sweep;
        sweep.request.degreeFrom = 1;
        sweep.request.degreeTo = 3;
        const char* bases[] = {"monomial", "hermite", "gaussian", "sparse-fourier", "fourier"};
        const char* models[] = {"linear", "bilinear", "nonlinear"};
        int n = 0;
        for (const char* b : bases)
            for (const char* m : models)
                for (int rho = 1; rho <= 3; ++rho) {
                    koopman::SweepCell c;
                    c.basis = b;
                    c.model = m;
                    c.degree = rho;
                    // One outlier at 40 must not squash the rest (0.004 … 0.07).
                    c.outcome.test.nrmse = ++n == 7 ? 40.0 : 0.004 + 0.0015 * n;
                    sweep.cells.push_back(c);
                }
        QCustomPlot plot;
        plot.resize(900, 500);
        kw::fillDegreePlot(&plot, sweep, 1);
        plot.replot();
        QCOMPARE(plot.graphCount(), 15);
        std::set<std::pair<QRgb, int>> looks;
        for (int i = 0; i < plot.graphCount(); ++i)
            looks.insert({plot.graph(i)->pen().color().rgb(), int(plot.graph(i)->pen().style())});
        QCOMPARE(int(looks.size()), 15);
        QCPAxis* y = plot.axisRect(0)->axis(QCPAxis::atLeft);
        QCOMPARE(y->scaleType(), QCPAxis::stLogarithmic);
        QVERIFY(y->range().lower < 0.005 && y->range().upper > 40.0);
        QCPAxis* x = plot.axisRect(0)->axis(QCPAxis::atBottom);
        auto fixed = x->ticker().dynamicCast<QCPAxisTickerFixed>();
        QVERIFY(fixed);
        QCOMPARE(fixed->tickStep(), 1.0);
        for (const double tick : x->tickVector())
            QCOMPARE(tick, std::round(tick));
    }

    void refusedFitLeavesNoStaleFigure() {
        kw::PlotsPanel panel;
        panel.resize(900, 600);
        kw::fillTracePlot(panel.tracePlot(), divergingTraces()); // an earlier fit's figure
        QVERIFY(panel.tracePlot()->axisRectCount() > 0);
        auto refused = std::make_shared<koopman::FitOutcome>();
        refused->status = koopman::FitStatus::Refused;
        kw::ResultEntry entry;
        entry.outcome = refused;
        panel.showEntry(entry, nullptr);
        QCOMPARE(panel.tracePlot()->axisRectCount(), 0);
        auto* title = qobject_cast<QCPTextElement*>(panel.tracePlot()->plotLayout()->element(0, 0));
        QVERIFY(title);
        QVERIFY2(title->text().contains("refused"), qPrintable(title->text()));
        QVERIFY(!title->text().contains("KNM"));
    }

    void pngExportsAtTheChosenDpi() {
        QTemporaryDir dir;
        QCustomPlot plot;
        plot.resize(600, 400);
        kw::fillTracePlot(&plot, divergingTraces());
        const QString file = dir.filePath("plot.png");
        QCOMPARE(kw::exportPlot(&plot, file, 600, 400, 300), QString());
        const QImage image(file);
        QCOMPARE(image.width(), 1875); // 600 · 300 / 96
        QCOMPARE(image.height(), 1250);
        QVERIFY(std::abs(image.dotsPerMeterX() - 300.0 / 0.0254) < 2.0);
        QVERIFY(!kw::exportPlot(&plot, dir.filePath("p.png"), 600, 400, 5000).isEmpty());
    }

    void theChosenDpiIsRemembered() {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().remove(QStringLiteral("export/pngDpi"));
        QCOMPARE(kw::rememberedPngDpi(), 300); // before any choice: print resolution
        kw::rememberPngDpi(150);
        QCOMPARE(kw::rememberedPngDpi(), 150);
        kw::rememberPngDpi(5000); // out of range: the bound, never an unusable value
        QCOMPARE(kw::rememberedPngDpi(), 1200);
        kw::rememberPngDpi(150);
        QTemporaryDir dir;
        QCustomPlot plot;
        plot.resize(480, 320);
        kw::fillTracePlot(&plot, divergingTraces());
        const QString file = dir.filePath("plot.png");
        QCOMPARE(kw::exportPlot(&plot, file, 480, 320, kw::rememberedPngDpi()), QString());
        const QImage image(file);
        QCOMPARE(image.width(), 750); // 480 · 150 / 96
        QCOMPARE(image.height(), 500);
        QVERIFY(std::abs(image.dotsPerMeterX() - 150.0 / 0.0254) < 2.0);
    }
};

QTEST_MAIN(PlotReadabilityTest)
#include "PlotReadabilityTest.moc"
