// The Results table shows a fit that is `ok` but has numerical-health warnings (docs/health.md)
// with a warning icon on its Status cell and the warnings in words as the tooltip, also after
// the table is saved into a workspace and read back; a fit without warnings has no icon.
#include "gui/panels/ResultsPanel.h"

#include <QStandardItemModel>
#include <QtTest>

#include <memory>

namespace {

std::shared_ptr<koopman::FitOutcome> outcome(std::vector<std::string> warnings) {
    auto o = std::make_shared<koopman::FitOutcome>();
    o->config.model = "nonlinear";
    o->config.basis = "fourier";
    o->config.basisParams = {{"degree", 4}};
    o->test.nrmse = 15.98;
    o->train.nrmse = 0.01;
    koopman::FitHealth h;
    h.stability = koopman::StabilityHealth{"A", 0.9, 0, ""};
    h.warnings = std::move(warnings);
    o->health = h;
    return o;
}

} // namespace

class ResultsHealthTest : public QObject {
    Q_OBJECT
private slots:
    void aWarningShowsAsAnIconWithItsWords() {
        kw::ResultsPanel panel;
        panel.addFit(outcome({"test NRMSE 15.98 is above 1: worse than a constant at the mean"}));
        panel.addFit(outcome({}));
        const QStandardItem* warned = panel.model()->item(0, kw::ResultsPanel::Status);
        QVERIFY(!warned->icon().isNull());
        QVERIFY(warned->toolTip().contains(QStringLiteral("worse than a constant at the mean")));
        QCOMPARE(warned->data(kw::ResultsPanel::HealthWarningsRole).toInt(), 1);
        const QStandardItem* clean = panel.model()->item(1, kw::ResultsPanel::Status);
        QVERIFY(clean->icon().isNull());
        QVERIFY(clean->toolTip().isEmpty());

        kw::ResultsPanel restored;
        QCOMPARE(restored.setState(panel.state()), QString());
        QCOMPARE(restored.rowCount(), 2);
        const QStandardItem* again = restored.model()->item(0, kw::ResultsPanel::Status);
        QVERIFY(!again->icon().isNull());
        QVERIFY(again->toolTip().contains(QStringLiteral("NRMSE 15.98")));
    }
};

QTEST_MAIN(ResultsHealthTest)
#include "ResultsHealthTest.moc"
