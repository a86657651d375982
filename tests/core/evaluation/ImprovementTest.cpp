// The one improvement formula, (NRMSE_SSM − NRMSE)/NRMSE_SSM (METHOD.md §7), against its
// closed form, and null wherever it has no meaning.
#include "koopman/evaluation/Improvement.h"
#include "koopman/evaluation/FitRunner.h"

#include <QtTest>

#include <limits>

using koopman::improvementOverSsm;

class ImprovementTest : public QObject {
    Q_OBJECT

private slots:
    void closedForm() {
        QCOMPARE(*improvementOverSsm(0.2, 0.15), (0.2 - 0.15) / 0.2);
        QCOMPARE(*improvementOverSsm(0.2, 0.3), (0.2 - 0.3) / 0.2); // worse than the SSM
        QCOMPARE(*improvementOverSsm(0.4, 0.0), 1.0);               // a perfect fit
    }

    void nullWhenAnythingIsMissingOrZero() {
        QVERIFY(!improvementOverSsm(std::nullopt, 0.1));
        QVERIFY(!improvementOverSsm(0.1, std::nullopt));
        QVERIFY(!improvementOverSsm(0.0, 0.1));
        QVERIFY(!improvementOverSsm(-0.1, 0.1));
        QVERIFY(!improvementOverSsm(std::numeric_limits<double>::quiet_NaN(), 0.1));
    }

    void bothSetsOfAFit() {
        koopman::FitOutcome ssm;
        ssm.train.nrmse = 0.5;
        ssm.test.nrmse = 0.25;
        koopman::FitOutcome fit;
        fit.train.nrmse = 0.25;
        fit.test.nrmse = std::nullopt; // diverged on the test parts
        const koopman::Improvement gain = improvementOverSsm(ssm, fit);
        QCOMPARE(gain.train, std::optional<double>(0.5));
        QVERIFY(!gain.test);
    }
};

QTEST_GUILESS_MAIN(ImprovementTest)
#include "ImprovementTest.moc"
