// The one trace builder (koopman::simulateTraces) on a hand-made session whose every number
// is known: the parts of a role laid end to end from t = 0, one NaN separator row between
// parts, predictions in original units, NaN before k = d, where the run is not finite and
// after a divergence, and the row and time of the divergence.
#include "ScriptedModel.h"
#include "TestSupport.h"

#include "koopman/Error.h"
#include "koopman/evaluation/Traces.h"

#include <QtTest>

#include <cmath>
#include <limits>

using koopman::Index;

namespace {

koopman::Run makeRun(const std::string& name, koopman::RunRole role, Index samples, double t0,
                     double y0) {
    koopman::Run r;
    r.name = name;
    r.role = role;
    r.t = koopman::Vector::LinSpaced(samples, t0, t0 + 0.5 * double(samples - 1));
    r.u = koopman::Matrix::Zero(samples, 1);
    r.y = koopman::Vector::LinSpaced(samples, y0, y0 + double(samples - 1));
    return r;
}

/// Ts = 0.5 s. Run A: t = 10 … 13, y = 0 … 6, split at 4 (rows 4–6 test). Run B (test):
/// t = 0 … 2, y = 10 … 14, a gap after row 1. Test parts: A[4..6], B[0..1], B[2..4].
koopman::Session knownSession() {
    koopman::Session s;
    s.name = "known";
    s.samplePeriod = 0.5;
    s.inputs = {{"u", "-"}};
    s.outputs = {{"y", "deg"}};
    koopman::Run a = makeRun("A", koopman::RunRole::Split, 7, 10.0, 0.0);
    a.split = 4;
    koopman::Run b = makeRun("B", koopman::RunRole::Test, 5, 0.0, 10.0);
    b.gaps = {1};
    s.runs = {a, b};
    return s;
}

/// Scaled residual 0.25 (0.5 in original units: output half-range 2), +inf at run A's row 6,
/// and the second part of run B diverges at once (k = d).
kwtest::ScriptedModel knownModel() {
    return kwtest::ScriptedModel(
        1,
        [](const koopman::Part& p, Index k, Index) {
            return p.run == "A" && p.firstRow + k == 6 ? std::numeric_limits<double>::infinity()
                                                       : 0.25;
        },
        [](const koopman::Part& p) { return p.run == "B" && p.firstRow == 2; });
}

const koopman::Scaling kScaling({{0.0, 1.0}}, {{1.0, 2.0}});

} // namespace

class TracesTest : public QObject {
    Q_OBJECT

private slots:
    void testPartsLaidEndToEnd() {
        const auto traces = koopman::simulateTraces(knownModel(), kScaling, knownSession(),
                                                    koopman::PartRole::Test);
        // 3 + 2 + 3 samples and a separator between each two parts.
        const std::vector<double> time{0.0, 0.5, 1.0, 1.25, 1.5, 2.0, 2.25, 2.5, 3.0, 3.5};
        QCOMPARE(traces.time, time);
        QCOMPARE(traces.separators, (std::vector<std::size_t>{3, 6}));
        QCOMPARE(traces.measured.size(), std::size_t(1));
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const std::vector<double> measured{4, 5, 6, nan, 10, 11, nan, 12, 13, 14};
        const std::vector<double> predicted{nan, 5.5, nan, nan, nan, 11.5, nan, nan, nan, nan};
        for (std::size_t k = 0; k < time.size(); ++k) {
            const auto same = [](double a, double b) {
                return std::isnan(a) ? std::isnan(b) : a == b;
            };
            QVERIFY2(same(measured[k], traces.measured[0][k]),
                     qPrintable(QString("measured row %1").arg(k)));
            QVERIFY2(same(predicted[k], traces.predicted[0][k]),
                     qPrintable(QString("predicted row %1").arg(k)));
        }
        QVERIFY(traces.diverged);
        QCOMPARE(traces.divergedAt, std::optional<std::size_t>(8)); // the third part's k = d
        QCOMPARE(traces.divergedAtTime, std::optional<double>(3.0));
    }

    void trainingPartsHaveNoSeparator() {
        const auto traces = koopman::simulateTraces(knownModel(), kScaling, knownSession(),
                                                    koopman::PartRole::Train);
        QCOMPARE(traces.time, (std::vector<double>{0.0, 0.5, 1.0, 1.5}));
        QVERIFY(traces.separators.empty());
        QCOMPARE(traces.measured[0], (std::vector<double>{0, 1, 2, 3}));
        QVERIFY(std::isnan(traces.predicted[0][0]));
        QCOMPARE(traces.predicted[0][3], 3.5);
        QVERIFY(!traces.diverged);
        QVERIFY(!traces.divergedAt);
    }

    void sessionWithoutThePartsRoleIsAnError() {
        koopman::Session s = knownSession();
        s.runs.resize(1);
        s.runs[0].role = koopman::RunRole::Train;
        try {
            (void)koopman::simulateTraces(knownModel(), kScaling, s, koopman::PartRole::Test);
            QFAIL("expected an InputError");
        } catch (const koopman::InputError& e) {
            QVERIFY2(QString(e.what()).contains("'known' has no test part"), e.what());
        }
    }
};

QTEST_GUILESS_MAIN(TracesTest)
#include "TracesTest.moc"
