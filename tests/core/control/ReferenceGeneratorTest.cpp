// The reference generator (docs/control.md "Making a reference"): each shape against its
// closed form, inside the training range by default, a requested excursion warned about with
// the samples counted independently and clipped (or kept), bad requests refused, and the
// written REF.csv read back by the reader `control` uses.
#include "koopman/Error.h"
#include "koopman/control/ReferenceGenerator.h"

#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

namespace {

using koopman::ReferenceRequest;
using koopman::ReferenceShape;

const koopman::ChannelList kPlane{{"tip_x", "mm"}, {"tip_y", "mm"}};
const std::vector<koopman::ChannelScale> kPlaneRange{{2.0, 60.0}, {-1.0, 50.0}};
constexpr double kPi = 3.14159265358979323846;

ReferenceRequest request(ReferenceShape shape) {
    ReferenceRequest q;
    q.shape = shape;
    q.ts = 0.1;
    q.settle = 5.0;
    q.duration = 40.0;
    q.period = 8.0;
    q.hold = 4.0;
    return q;
}

double tauOf(const ReferenceRequest& q, koopman::Index k) {
    return std::max(double(k) * q.ts - q.settle, 0.0);
}

void verifyInside(const koopman::Matrix& r, const std::vector<koopman::ChannelScale>& range) {
    for (koopman::Index j = 0; j < r.cols(); ++j) {
        QVERIFY(r.col(j).minCoeff() >= range[j].center - range[j].half);
        QVERIFY(r.col(j).maxCoeff() <= range[j].center + range[j].half);
    }
}

} // namespace

class ReferenceGeneratorTest : public QObject {
    Q_OBJECT

private slots:
    void sineIsItsClosedFormHeldThroughTheSettleTime() {
        const ReferenceRequest q = request(ReferenceShape::Sine);
        const auto g = koopman::generateReference(q, kPlane, kPlaneRange);
        const koopman::Matrix& r = g.reference.values;
        QCOMPARE(r.rows(), koopman::Index(450)); // (5 + 40) / 0.1
        QVERIFY(g.warnings.empty());
        for (koopman::Index k = 0; k < r.rows(); ++k)
            for (int j = 0; j < 2; ++j) {
                const double want = kPlaneRange[j].center +
                                    0.5 * kPlaneRange[j].half *
                                        std::sin(2 * kPi * tauOf(q, k) / q.period + kPi * j);
                QVERIFY2(std::abs(r(k, j) - want) < 1e-12, qPrintable(QString::number(k)));
            }
        QCOMPARE(r(0, 1), r(50, 1)); // held until t = settle
        verifyInside(r, kPlaneRange);
    }

    void circleKeepsItsRadiusAndFigureEightCrossesItsCentreTwiceALap() {
        ReferenceRequest q = request(ReferenceShape::Circle);
        q.amplitude = {20.0, 20.0};
        const auto circle = koopman::generateReference(q, kPlane, kPlaneRange);
        for (koopman::Index k = 0; k < circle.reference.samples(); ++k) {
            const double dx = circle.reference.values(k, 0) - 2.0;
            const double dy = circle.reference.values(k, 1) + 1.0;
            QVERIFY(std::abs(std::hypot(dx, dy) - 20.0) < 1e-9);
        }
        q.shape = ReferenceShape::FigureEight;
        const auto eight = koopman::generateReference(q, kPlane, kPlaneRange);
        const koopman::Matrix& r = eight.reference.values;
        int crossings = 0; // of x through its centre after the settle time, over 5 laps
        for (koopman::Index k = 51; k < r.rows(); ++k)
            crossings += (r(k - 1, 0) - 2.0) * (r(k, 0) - 2.0) < 0.0;
        QCOMPARE(crossings, 9); // 2 a lap over 40 s / 8 s, the first at τ = 0 not counted
        for (koopman::Index k = 0; k < r.rows(); ++k) // y = c + a sin(2ωτ)
            QVERIFY(std::abs(r(k, 1) - (-1.0 + 20.0 * std::sin(4 * kPi * tauOf(q, k) / 8.0))) <
                    1e-12);
    }

    void stepsHoldLevelsInsideTheRangeAndTheSeedPicksThem() {
        ReferenceRequest q = request(ReferenceShape::Steps);
        const auto a = koopman::generateReference(q, kPlane, kPlaneRange);
        const koopman::Matrix& r = a.reference.values;
        for (koopman::Index k = 1; k < r.rows(); ++k) {
            const bool newLevel = std::floor(tauOf(q, k) / q.hold + 1e-9) !=
                                  std::floor(tauOf(q, k - 1) / q.hold + 1e-9);
            if (!newLevel)
                QCOMPARE(r(k, 0), r(k - 1, 0));
        }
        // Ten levels (40 s / 4 s), all different, within centre ± fraction × half.
        std::vector<double> levels;
        for (koopman::Index k = 50; k < r.rows(); k += 40)
            levels.push_back(r(k, 0));
        QCOMPARE(int(levels.size()), 10);
        for (std::size_t i = 0; i < levels.size(); ++i) {
            QVERIFY(std::abs(levels[i] - 2.0) <= 30.0);
            for (std::size_t m = 0; m < i; ++m)
                QVERIFY(levels[i] != levels[m]);
        }
        q.seed = 3;
        const auto b = koopman::generateReference(q, kPlane, kPlaneRange);
        QVERIFY(b.reference.values(60, 0) != r(60, 0));
        QCOMPARE(koopman::generateReference(q, kPlane, kPlaneRange).reference.values,
                 b.reference.values);
    }

    void aRequestLeavingTheRangeIsWarnedCountedAndClipped() {
        ReferenceRequest q = request(ReferenceShape::Sine);
        q.amplitude = {70.0, 10.0}; // tip_x: 2 ± 70 leaves 2 ± 60; tip_y stays inside
        q.clip = false;
        const auto kept = koopman::generateReference(q, kPlane, kPlaneRange);
        int outside = 0;
        for (koopman::Index k = 0; k < kept.reference.samples(); ++k)
            outside += std::abs(kept.reference.values(k, 0) - 2.0) > 60.0;
        QVERIFY(outside > 0);
        QCOMPARE(int(kept.warnings.size()), 1);
        const QString w = QString::fromStdString(kept.warnings[0]);
        QVERIFY2(w.contains("'tip_x'") && w.contains(QString::number(outside) + " of 450") &&
                     w.contains("-58") && w.contains("62") && w.contains("kept as asked"),
                 qPrintable(w));
        QCOMPARE(kept.reference.values.col(0).maxCoeff(), 72.0);
        q.clip = true;
        const auto clipped = koopman::generateReference(q, kPlane, kPlaneRange);
        QVERIFY(QString::fromStdString(clipped.warnings.at(0)).contains("clipped to the range"));
        QCOMPARE(clipped.reference.values.col(0).maxCoeff(), 62.0);
        verifyInside(clipped.reference.values, kPlaneRange);
        QCOMPARE(clipped.reference.values.col(1), kept.reference.values.col(1));
    }

    void badRequestsAreRefusedWithTheReason() {
        const koopman::ChannelList one{{"angle", "deg"}};
        const std::vector<koopman::ChannelScale> oneRange{{45.0, 45.0}};
        const auto refused = [&](const ReferenceRequest& q, const koopman::ChannelList& outs,
                                 const std::vector<koopman::ChannelScale>& range) {
            try {
                (void)koopman::generateReference(q, outs, range);
            } catch (const koopman::InputError& e) {
                return QString::fromUtf8(e.what());
            }
            return QString();
        };
        QVERIFY(refused(request(ReferenceShape::Circle), one, oneRange).contains("two different"));
        ReferenceRequest q = request(ReferenceShape::Sine);
        q.center = {1.0};
        QVERIFY(refused(q, kPlane, kPlaneRange).contains("centre has 1 values for 2 outputs"));
        q = request(ReferenceShape::Sine);
        q.period = 0.0;
        QVERIFY(refused(q, kPlane, kPlaneRange).contains("period must be a positive"));
        QVERIFY(refused(request(ReferenceShape::Steps), one, kPlaneRange).contains("disagree"));
        bool threw = false;
        try {
            (void)koopman::referenceShapeFromString("square");
        } catch (const koopman::InputError& e) {
            threw = QString::fromUtf8(e.what()).contains("steps, sine, circle, figure8");
        }
        QVERIFY(threw);
    }

    void theWrittenFileIsWhatControlReads() {
        QTemporaryDir dir;
        const auto g = koopman::generateReference(request(ReferenceShape::FigureEight), kPlane,
                                                  kPlaneRange);
        const std::string file = dir.filePath(QStringLiteral("ref.csv")).toStdString();
        koopman::writeReferenceCsv(file, g.reference, kPlane, 0.1);
        const koopman::Reference back = koopman::readReferenceCsv(file, kPlane, 0.1);
        QCOMPARE(back.samples(), g.reference.samples());
        QVERIFY((back.values - g.reference.values).cwiseAbs().maxCoeff() < 1e-7);
        bool threw = false;
        try {
            koopman::writeReferenceCsv(dir.filePath(QStringLiteral("no/such/ref.csv")).toStdString(),
                                       g.reference, kPlane, 0.1);
        } catch (const koopman::InputError& e) {
            threw = QString::fromUtf8(e.what()).contains("no/such/ref.csv: can not be written");
        }
        QVERIFY(threw);
    }
};

QTEST_GUILESS_MAIN(ReferenceGeneratorTest)
#include "ReferenceGeneratorTest.moc"
