// The guard before anything runs (issue 13 item 7), offscreen:
// - Fit and F5 are disabled while the setup would be refused, the reason in the tooltip;
// - Sweep and F6 are disabled while the grid is bad or every cell would be refused;
// - durations read in human units ("about 6 h", "10 min"), never "2.06e+07 s";
// - a long guard text wraps into a fixed-height label, elided, the full text in its
//   tooltip, and neither it nor a long status message resizes the window.
#include "gui/MainWindow.h"
#include "gui/panels/ElidedLabel.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/ParameterForm.h"
#include "gui/panels/ParameterWidgets.h"
#include "gui/panels/SessionPanel.h"
#include "gui/panels/SweepGridBox.h"
#include "koopman/evaluation/FitGuard.h"
#include "registry/PluginRegistry.h"

#include "GuiFixture.h"

#include <QAction>
#include <QMenuBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QtTest>

namespace {

QAction* runAction(const kw::MainWindow& window, const QString& text) {
    for (QAction* menu : window.menuBar()->actions())
        if (menu->menu())
            for (QAction* a : menu->menu()->actions())
                if (QString(a->text()).remove(QLatin1Char('&')) == text) // "&Fit": its mnemonic
                    return a;
    return nullptr;
}

// "2.06e+07 s", "1e+03 s": seconds in exponent notation.
const QRegularExpression kRawSeconds(QStringLiteral(R"(\d(\.\d+)?e[+-]?\d+ ?s\b)"));

} // namespace

class GuardFeedbackTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::unique_ptr<kw::MainWindow> window_;

    kw::ModelSetupPanel* setup() const { return window_->modelSetupPanel(); }
    QPushButton* button(const char* name) const {
        return setup()->findChild<QPushButton*>(QString::fromLatin1(name));
    }

private slots:
    void initTestCase() {
        registry_ = kwtest::loadPlugins();
        window_ = kwtest::openWindow(*registry_, kwtest::pendulumSession(), QSize(1366, 690));
        QVERIFY(window_);
    }

    void aRefusedFitCannotBeStarted() {
        setup()->setModel(QStringLiteral("linear"));
        setup()->setBasis(QStringLiteral("monomial"));
        setup()->setDegree(2);
        QVERIFY(!setup()->wouldBeRefused());
        QVERIFY(button("fitButton")->isEnabled());
        QVERIFY(runAction(*window_, QStringLiteral("Fit"))->isEnabled());

        setup()->setBasis(QStringLiteral("gaussian"));
        setup()->setDegree(100000); // 100,000 centres: far beyond any memory
        QVERIFY(setup()->wouldBeRefused());
        QVERIFY(!button("fitButton")->isEnabled());
        QVERIFY(!runAction(*window_, QStringLiteral("Fit"))->isEnabled());
        const QString reason = setup()->findChild<QLabel*>(QStringLiteral("guardLabel"))->toolTip();
        QVERIFY(!reason.isEmpty());
        QVERIFY2(button("fitButton")->toolTip().contains(reason),
                 qPrintable(button("fitButton")->toolTip()));

        setup()->setDegree(2);
        QVERIFY(button("fitButton")->isEnabled());
        QVERIFY(runAction(*window_, QStringLiteral("Fit"))->isEnabled());
    }

    void aSweepThatCannotRunIsDisabledWithItsReason() {
        setup()->setSweepBases({QStringLiteral("monomial")});
        setup()->setSweepModels({QStringLiteral("linear")});
        setup()->setSweepDegrees(1, 2);
        QVERIFY(!setup()->sweepWouldBeRefused());
        QVERIFY(button("sweepButton")->isEnabled());
        QVERIFY(runAction(*window_, QStringLiteral("Sweep"))->isEnabled());
        QVERIFY2(setup()->sweepGrid()->verdictText().startsWith(QStringLiteral("3 cells")),
                 qPrintable(setup()->sweepGrid()->verdictText()));

        // A 1 KiB memory limit: every cell is refused.
        QVERIFY(kw::setParameterWidgetValue(setup()->runParameters()->widget("max_memory"),
                                            1.0 / (1024.0 * 1024.0)));
        QVERIFY(setup()->sweepWouldBeRefused());
        QVERIFY(!button("sweepButton")->isEnabled());
        QVERIFY(!runAction(*window_, QStringLiteral("Sweep"))->isEnabled());
        QVERIFY2(button("sweepButton")
                     ->toolTip()
                     .contains(QStringLiteral("every cell would be refused")),
                 qPrintable(button("sweepButton")->toolTip()));
        QVERIFY2(button("sweepButton")->toolTip().contains(QStringLiteral("memory")),
                 qPrintable(button("sweepButton")->toolTip()));
        QVERIFY(kw::setParameterWidgetValue(setup()->runParameters()->widget("max_memory"), 0.0));
        QVERIFY(button("sweepButton")->isEnabled());

        // A model no plugin provides: the grid itself is refused, in the sweep's words.
        setup()->setSweepModels({QStringLiteral("nosuch")});
        QVERIFY(!button("sweepButton")->isEnabled());
        QVERIFY2(
            button("sweepButton")->toolTip().contains(QStringLiteral("unknown model 'nosuch'")),
            qPrintable(button("sweepButton")->toolTip()));
        setup()->setSweepModels({QStringLiteral("linear")});
        QVERIFY(button("sweepButton")->isEnabled());
    }

    void durationsReadInHumanUnits() {
        // A cell over a sweep's 10 min limit at a slow rate: the reason says hours or days.
        koopman::FitRequest request = setup()->fitRequest();
        request.maxSeconds = 600.0;
        request.rate.flopsPerSecond = 1.0; // one flop a second: any fit takes days
        request.rate.source = "KOOPMAN_FLOPS_RATE";
        const koopman::GuardVerdict v =
            koopman::assessFit(window_->sessionPanel()->session(), request, registry_->lookup());
        QCOMPARE(v.decision, koopman::GuardDecision::RefusedTime);
        const QString reason = QString::fromStdString(v.reason);
        QVERIFY2(reason.contains(QStringLiteral("over the time limit of 10 min")),
                 qPrintable(reason));
        QVERIFY2(QRegularExpression(QStringLiteral(R"(about \d+(\.\d+)? (h|days|min) at)"))
                     .match(reason)
                     .hasMatch(),
                 qPrintable(reason));
        QVERIFY2(!kRawSeconds.match(reason).hasMatch(), qPrintable(reason));
        // The setup's labels too.
        for (const QString& label : {QStringLiteral("memory"), QStringLiteral("guard")})
            QVERIFY2(!kRawSeconds.match(setup()->labelText(label)).hasMatch(),
                     qPrintable(setup()->labelText(label)));
        QVERIFY2(!kRawSeconds.match(setup()->sweepGrid()->verdictText()).hasMatch(),
                 qPrintable(setup()->sweepGrid()->verdictText()));
    }

    void aLongGuardTextNeverResizesTheWindow() {
        QApplication::processEvents();
        const QSize before = window_->size();
        auto* guard = setup()->findChild<kw::ElidedLabel*>(QStringLiteral("guardLabel"));
        QVERIFY(guard);
        const int height = guard->height();
        const int width = guard->width();

        setup()->setBasis(QStringLiteral("gaussian"));
        setup()->setDegree(100000);
        QApplication::processEvents();
        const QString text = setup()->labelText(QStringLiteral("guard"));
        QVERIFY2(text.size() > 200, qPrintable(text)); // long enough to wrap at any width
        QCOMPARE(guard->height(), height);
        QCOMPARE(guard->width(), width);
        QVERIFY(guard->isElided());
        QVERIFY2(guard->toolTip().size() >=
                     text.size() - QStringLiteral("would be refused: ").size(),
                 qPrintable(guard->toolTip()));
        QCOMPARE(window_->size(), before);

        // A long status message (a missing file with a long name) neither.
        const QString missing = QStringLiteral("/no/such/") + QString(600, QLatin1Char('x'));
        QVERIFY(!window_->openPath(missing));
        QApplication::processEvents();
        QVERIFY2(window_->statusText().size() > 100, qPrintable(window_->statusText()));
        QCOMPARE(window_->size(), before);
        QVERIFY(window_->minimumSizeHint().width() <= 1366);
        setup()->setDegree(2);
    }

    void cleanupTestCase() { window_.reset(); }
};

QTEST_MAIN(GuardFeedbackTest)
#include "GuardFeedbackTest.moc"
