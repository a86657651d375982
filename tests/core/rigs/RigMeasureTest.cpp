// Rig::measure(): a lock-step controller reads sample k before it picks that sample's duties.
// Measuring first must not change the run: the same readings, in the same noise stream, as
// step() alone on a twin rig of the same seed; measuring twice reads the same sample; a vent
// drops the reading of the state it left.
#include "koopman/rigs/Rig.h"

#include <QtTest>

class RigMeasureTest : public QObject {
    Q_OBJECT

private slots:
    void measuringFirstChangesNothing_data() {
        QTest::addColumn<QString>("rig");
        QTest::newRow("soft2d") << "soft2d";
        QTest::newRow("soft3d") << "soft3d";
    }
    void measuringFirstChangesNothing() {
        QFETCH(QString, rig);
        auto measured = koopman::makeVirtualRig(rig.toStdString(), 5);
        auto plain = koopman::makeVirtualRig(rig.toStdString(), 5);
        const auto m = static_cast<koopman::Index>(plain->inputs().size());
        for (int k = 0; k < 200; ++k) {
            koopman::Vector duties(m);
            for (koopman::Index i = 0; i < m; ++i) {
                const auto& ch = plain->inputs()[std::size_t(i)];
                duties(i) = ch.min + (ch.max - ch.min) * (0.5 + 0.5 * std::sin(0.05 * k + i));
            }
            const koopman::RigSample first = measured->measure();
            const koopman::RigSample again = measured->measure();
            QVERIFY(first.outputs == again.outputs);
            QCOMPARE(first.t, k * plain->samplePeriod());
            QCOMPARE(first.duties.size(), koopman::Index(0));
            const koopman::RigSample stepped = measured->step(duties);
            const koopman::RigSample expected = plain->step(duties);
            QVERIFY(stepped.outputs == first.outputs);
            QVERIFY(stepped.outputs == expected.outputs);
            QVERIFY(stepped.pressures == expected.pressures);
            QVERIFY(stepped.duties == expected.duties);
            QCOMPARE(measured->sampleIndex(), plain->sampleIndex());
        }
    }

    void ventDropsTheReading() {
        auto rig = koopman::makeVirtualRig("soft2d", 1);
        koopman::Vector full = koopman::Vector::Constant(1, rig->inputs()[0].max);
        for (int k = 0; k < 30; ++k)
            (void)rig->step(full);
        const koopman::RigSample bent = rig->measure();
        QVERIFY(bent.outputs(0) > 20.0); // bent well away from rest
        rig->vent();
        const koopman::RigSample rest = rig->measure();
        QVERIFY(std::abs(rest.outputs(0)) < 3.0); // the vented, straight finger
    }
};

QTEST_GUILESS_MAIN(RigMeasureTest)
#include "RigMeasureTest.moc"
