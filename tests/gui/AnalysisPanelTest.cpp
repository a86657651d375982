// The Analysis tab, offscreen: a fitted KLM selected in the Results table is analysed off the
// GUI thread once the tab is shown — poles with the unit circle and the mode table, a Bode
// line per input–output pair, the horizon curve (h = 1 is the one-step score) and the
// residual correlations — and a KNM says it has no state matrix.
#include "gui/panels/AnalysisPanel.h"
#include "gui/MainWindow.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "gui/panels/SessionPanel.h"
#include "registry/PluginRegistry.h"

#include "GuiFixture.h"

#include <QLabel>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTableWidget>
#include <QtTest>
#include <qcustomplot.h>

class AnalysisPanelTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::unique_ptr<kw::MainWindow> window_;

    int fit(const QString& model) {
        kw::ModelSetupPanel* setup = window_->modelSetupPanel();
        setup->setModel(model);
        setup->setBasis(QStringLiteral("monomial"));
        setup->setDegree(2);
        setup->setDelays(1);
        const int row = window_->resultsPanel()->rowCount();
        QSignalSpy done(window_.get(), &kw::MainWindow::jobFinished);
        window_->runFit();
        if (!done.wait(120000))
            return -1;
        return row;
    }

private slots:
    void initTestCase() {
        registry_ = kwtest::loadPlugins();
        if (!registry_->basis("monomial") || !registry_->model("linear") ||
            !registry_->model("nonlinear"))
            QSKIP("the monomial basis and the linear/nonlinear plugins are not built");
        window_ = kwtest::openWindow(*registry_);
        QVERIFY(window_);
    }

    void klmIsAnalysedWhenTheTabIsShown() {
        kw::AnalysisPanel* analysis = window_->analysisPanel();
        QTabWidget* tabs = window_->plotsPanel()->tabs();
        QCOMPARE(tabs->widget(tabs->count() - 1), static_cast<QWidget*>(analysis));
        tabs->setCurrentIndex(0); // hidden: a selection waits for the tab
        const int row = fit(QStringLiteral("linear"));
        QVERIFY(row >= 0);
        window_->resultsPanel()->selectRow(row);
        QVERIFY(analysis->pending());
        QCOMPARE(analysis->shownCount(), 0);
        tabs->setCurrentWidget(analysis);
        QTRY_VERIFY_WITH_TIMEOUT(analysis->shownCount() > 0 && !analysis->pending(), 60000);
        const koopman::ModelAnalysis* a = analysis->current();
        QVERIFY(a && a->hasStateMatrix);
        QCOMPARE(a->samplePeriod, 0.05);
        QCOMPARE(analysis->modeTable()->rowCount(), int(a->order));
        QCOMPARE(int(a->modes.size()), int(a->order));
        const QList<QCustomPlot*> plots = analysis->plots();
        QCOMPARE(plots[0]->plottableCount(), 2); // unit circle + eigenvalues (none outside)
        QCOMPARE(plots[1]->graphCount(), 2 * 2); // magnitude and phase of u1→y and u2→y
        QCOMPARE(plots[1]->graph(0)->dataCount(), 200);
        QCOMPARE(plots[2]->graph(0)->dataCount(), 50);
        // Autocorrelation, two cross-correlations and the two band lines.
        QCOMPARE(plots[3]->graphCount(), 1 + 2 + 2);
        // h = 1 of the curve is the one-step score of the same model on the test parts.
        const kw::ResultEntry& e = window_->resultsPanel()->entry(row);
        std::vector<koopman::Part> test =
            koopman::partsOf(window_->sessionPanel()->session(), koopman::PartRole::Test);
        for (auto& p : test)
            p = e.outcome->scaling.scalePart(p);
        QCOMPARE(*a->horizon->nrmse[0], *koopman::scoreAhead(*e.outcome->model, test, 1).nrmse);
        QVERIFY(analysis->findChild<QLabel*>()->text().contains(QStringLiteral("spectral radius")));
    }

    void knmHasNoStateMatrix() {
        kw::AnalysisPanel* analysis = window_->analysisPanel();
        const int before = analysis->shownCount();
        const int row = fit(QStringLiteral("nonlinear"));
        QVERIFY(row >= 0);
        window_->resultsPanel()->selectRow(row);
        QTRY_VERIFY_WITH_TIMEOUT(analysis->shownCount() > before && !analysis->pending() &&
                                     analysis->current()->modelId == "nonlinear",
                                 60000);
        QVERIFY(!analysis->current()->hasStateMatrix);
        QCOMPARE(analysis->modeTable()->rowCount(), 0);
        QVERIFY(analysis->findChild<QLabel*>()->text().contains(QStringLiteral("no state matrix")));
        QVERIFY(analysis->current()->horizon); // the horizon curve applies to every model
        // The pole and Bode plots say why in their middle, wrapped to fit the square pole plot
        // (one line of the note was cut at both of its edges): the whole note, no line over 28.
        const QString note = QString::fromStdString(analysis->current()->note);
        const QList<QCustomPlot*> plots = analysis->plots();
        for (QCustomPlot* plot : {plots.at(0), plots.at(1)}) {
            QCPItemText* text = nullptr;
            for (int i = 0; i < plot->itemCount() && !text; ++i)
                text = qobject_cast<QCPItemText*>(plot->item(i));
            QVERIFY(text);
            QCOMPARE(text->text().split(QLatin1Char('\n')).join(QLatin1Char(' ')), note);
            for (const QString& line : text->text().split(QLatin1Char('\n')))
                QVERIFY2(line.size() <= 28, qPrintable(line));
        }
    }
};

QTEST_MAIN(AnalysisPanelTest)
#include "AnalysisPanelTest.moc"
