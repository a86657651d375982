// The Model setup's guard label and the fit say the same: for a table of setups on the
// pendulum session, the label's "would be refused" (and the disabled Fit button) holds
// exactly when runFit refuses the same request.
#include "gui/MainWindow.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/SessionPanel.h"
#include "registry/PluginRegistry.h"

#include "GuiFixture.h"

#include <QPushButton>
#include <QtTest>

class GuardVerdictTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::unique_ptr<kw::MainWindow> window_;
    int refusals_ = 0;
    int accepted_ = 0;

private slots:
    void initTestCase() {
        registry_ = kwtest::loadPlugins();
        window_ = kwtest::openWindow(*registry_, kwtest::pendulumSession(), QSize()); // never shown
        QVERIFY(window_);
    }

    void labelAndFitAgree_data() {
        QTest::addColumn<QString>("model");
        QTest::addColumn<QString>("basis");
        QTest::addColumn<int>("degree");
        QTest::addColumn<int>("delays");
        QTest::newRow("KLM monomial 2") << "linear"
                                        << "monomial" << 2 << 1;
        QTest::newRow("KBM hermite 3, d = 2") << "bilinear"
                                              << "hermite" << 3 << 2;
        QTest::newRow("KNM sparse-fourier 2") << "nonlinear"
                                              << "sparse-fourier" << 2 << 1;
        QTest::newRow("SSM") << "ssm"
                             << "monomial" << 1 << 1;
        QTest::newRow("KLM gaussian 50") << "linear"
                                         << "gaussian" << 50 << 0;
        QTest::newRow("KNM fourier 6: memory") << "nonlinear"
                                               << "fourier" << 6 << 1;
        QTest::newRow("KLM fourier 12, d = 3: memory") << "linear"
                                                       << "fourier" << 12 << 3;
        QTest::newRow("KNM monomial 12, d = 5") << "nonlinear"
                                                << "monomial" << 12 << 5;
        QTest::newRow("KLM gaussian 100000") << "linear"
                                             << "gaussian" << 100000 << 1;
        QTest::newRow("KNM gaussian 30000") << "nonlinear"
                                            << "gaussian" << 30000 << 1;
    }

    void labelAndFitAgree() {
        QFETCH(QString, model);
        QFETCH(QString, basis);
        QFETCH(int, degree);
        QFETCH(int, delays);
        kw::ModelSetupPanel* setup = window_->modelSetupPanel();
        setup->setModel(model);
        setup->setBasis(basis);
        setup->setDegree(degree);
        setup->setDelays(delays);
        const koopman::FitRequest request = setup->fitRequest();
        QCOMPARE(request.config.delays, delays);
        if (request.config.model != "ssm")
            QCOMPARE(request.config.degree(), degree);
        const bool shown = setup->wouldBeRefused();
        QCOMPARE(setup->findChild<QPushButton*>(QStringLiteral("fitButton"))->isEnabled(), !shown);
        QCOMPARE(setup->labelText(QStringLiteral("guard"))
                     .startsWith(QStringLiteral("would be refused")),
                 shown);
        const koopman::FitOutcome outcome =
            koopman::runFit(window_->sessionPanel()->session(), request, registry_->lookup());
        const bool refused = outcome.status == koopman::FitStatus::Refused;
        QVERIFY2(shown == refused,
                 qPrintable(QStringLiteral("label: %1; fit: %2 %3")
                                .arg(setup->labelText(QStringLiteral("guard")),
                                     QString::fromLatin1(koopman::toString(outcome.status)),
                                     QString::fromStdString(outcome.reason))));
        // Not only the verdict: the label says the fit's own reason.
        if (refused)
            QVERIFY2(setup->labelText(QStringLiteral("guard"))
                         .contains(QString::fromStdString(outcome.reason)),
                     qPrintable(setup->labelText(QStringLiteral("guard"))));
        (refused ? refusals_ : accepted_) += 1;
    }

    void theTableHasBothVerdicts() {
        QVERIFY(refusals_ >= 2);
        QVERIFY(accepted_ >= 2);
    }

    void cleanupTestCase() { window_.reset(); }
};

QTEST_MAIN(GuardVerdictTest)
#include "GuardVerdictTest.moc"
