// METHOD.md §1 validation: every malformed session is an InputError whose message names the
// place (file, run, row as the CSV line with the 0-based sample, column, field); findings that
// are only suspicious become Session::warnings.
#include "SessionFixtures.h"
#include "TestSupport.h"

#include "koopman/data/Part.h"
#include "koopman/data/SessionIo.h"
#include "koopman/prep/Scaling.h"

#include <QTemporaryDir>

namespace fs = std::filesystem;
using koopman::Session;

namespace {

const std::string kOneRun = R"([{"name": "a", "file": "runs/a.csv", "role": "train"}])";
const std::string kGood = "t,u,y\n0,1,2\n0.1,2,3\n0.2,4,1\n0.3,3,5\n0.4,0,4\n";

/// Writes session.json and (unless csv is the marker "-") runs/a.csv into `folder`.
fs::path makeSession(const QTemporaryDir& dir, const std::string& json, const std::string& csv) {
    const fs::path folder = fs::path(dir.path().toStdString()) / "s";
    kwtest::writeText(folder / "session.json", json);
    if (csv != "-")
        kwtest::writeText(folder / "runs/a.csv", csv);
    return folder;
}

} // namespace

class SessionValidationTest : public QObject {
    Q_OBJECT
private slots:
    void errorsNameThePlace_data() {
        QTest::addColumn<QString>("json");
        QTest::addColumn<QString>("csv");
        QTest::addColumn<QStringList>("expected");
        const auto one = QString::fromStdString(kwtest::sessionJson(kOneRun));
        const auto runs = [](const char* r) {
            return QString::fromStdString(kwtest::sessionJson(r));
        };
        const QString where = "runs/a.csv: run 'a'";

        QTest::newRow("non-numeric cell")
            << one << "t,u,y\n0,1,2\n0.1,2,3\n0.2,abc,3\n"
            << QStringList{where, "row 4 (sample 2)", "column 'u'", "not a number 'abc'"};
        QTest::newRow("NaN") << one << "t,u,y\n0,1,2\n0.1,2,NaN\n"
                             << QStringList{where, "row 3 (sample 1)", "column 'y'", "NaN"};
        QTest::newRow("empty cell")
            << one << "t,u,y\n0,1,2\n0.1,,3\n"
            << QStringList{where, "row 3 (sample 1)", "column 'u'", "empty cell"};
        QTest::newRow("inf") << one << "t,u,y\n0,1,2\n0.1,-inf,3\n"
                             << QStringList{where, "row 3 (sample 1)", "column 'u'", "infinite"};
        QTest::newRow("overflow") << one << "t,u,y\n0,1,2\n0.1,2,1e999\n"
                                  << QStringList{where, "row 3 (sample 1)", "column 'y'",
                                                 "out of the range"};
        QTest::newRow("ragged row")
            << one << "t,u,y\n0,1,2\n0.1,2\n0.2,3,4\n"
            << QStringList{where, "row 3 (sample 1)", "2 fields", "header has 3"};
        QTest::newRow("semicolons") << one << "t,u,y\n0;1;2\n"
                                    << QStringList{where, "row 2 (sample 0)", "separator"};
        QTest::newRow("empty file") << one << "" << QStringList{where, "empty file"};
        QTest::newRow("no data rows") << one << "t,u,y\n" << QStringList{where, "no data rows"};
        QTest::newRow("time not increasing")
            << one << "t,u,y\n0,1,2\n0.1,2,3\n0.1,3,4\n"
            << QStringList{where, "row 4 (sample 2)", "column 't'", "does not increase"};
        QTest::newRow("time going back")
            << one << "t,u,y\n0,1,2\n0.1,2,3\n0.05,3,4\n"
            << QStringList{where, "row 4 (sample 2)", "does not increase"};
        QTest::newRow("wrong header")
            << one << "t,y,u\n0,1,2\n0.1,2,3\n"
            << QStringList{where, "header 't,y,u'", "'t,u,y'", "column 2 is 'y'"};
        QTest::newRow("header too short") << one << "t,u\n0,1\n0.1,2\n"
                                          << QStringList{where, "header 't,u'", "2 columns"};
        QTest::newRow("file outside")
            << runs(R"([{"name": "a", "file": "../a.csv", "role": "train"}])") << "-"
            << QStringList{"run 'a'", "'../a.csv'", "outside the session folder"};
        QTest::newRow("file climbing out")
            << runs(R"([{"name": "a", "file": "runs/../../a.csv", "role": "test"}])") << "-"
            << QStringList{"run 'a'", "outside the session folder"};
        QTest::newRow("absolute file")
            << runs(R"([{"name": "a", "file": "/tmp/a.csv", "role": "train"}])") << "-"
            << QStringList{"run 'a'", "'/tmp/a.csv'", "absolute"};
        QTest::newRow("missing file")
            << runs(R"([{"name": "a", "file": "runs/gone.csv", "role": "train"}])") << "-"
            << QStringList{"runs/gone.csv", "run 'a'", "not found"};
        QTest::newRow("split at K") << runs(R"([{"name": "a", "file": "runs/a.csv", "split": 5}])")
                                    << QString::fromStdString(kGood)
                                    << QStringList{where, "split 5", "outside (0, K)", "K = 5"};
        QTest::newRow("split at 0")
            << runs(R"([{"name": "a", "file": "runs/a.csv", "split": 0}])")
            << QString::fromStdString(kGood) << QStringList{where, "split 0", "outside (0, K)"};
        QTest::newRow("negative split")
            << runs(R"([{"name": "a", "file": "runs/a.csv", "split": -2}])")
            << QString::fromStdString(kGood) << QStringList{"run 'a'", "'split'", "whole number"};
        QTest::newRow("gap out of range")
            << runs(R"([{"name": "a", "file": "runs/a.csv", "role": "train", "gaps": [1, 4]}])")
            << QString::fromStdString(kGood) << QStringList{where, "gaps[1] = 4", "out of range"};
        QTest::newRow("gaps not increasing")
            << runs(R"([{"name": "a", "file": "runs/a.csv", "role": "train", "gaps": [2, 1]}])")
            << QString::fromStdString(kGood)
            << QStringList{where, "gaps must increase", "gaps[1] = 1"};
        QTest::newRow("duplicate run names")
            << runs(R"([{"name": "a", "file": "runs/a.csv", "role": "train"},
                                                        {"name": "a", "file": "runs/a.csv", "role": "test"}])")
            << QString::fromStdString(kGood) << QStringList{"run 'a'", "used twice"};
        QTest::newRow("unknown role")
            << runs(R"([{"name": "a", "file": "runs/a.csv", "role": "validation"}])")
            << QString::fromStdString(kGood)
            << QStringList{"session.json", "run 'a'", "unknown role \"validation\""};
        QTest::newRow("no role") << runs(R"([{"name": "a", "file": "runs/a.csv"}])")
                                 << QString::fromStdString(kGood)
                                 << QStringList{"run 'a'", "'role'"};
        QTest::newRow("role and split")
            << runs(R"([{"name": "a", "file": "runs/a.csv", "role": "train", "split": 2}])")
            << QString::fromStdString(kGood) << QStringList{"run 'a'", "both 'role'"};
        QTest::newRow("invalid JSON")
            << "{\"format\": \"koopman-session\", " << QString::fromStdString(kGood)
            << QStringList{"session.json", "not valid JSON"};
        QTest::newRow("no inputs") << R"({"name": "x", "outputs": [{"name": "y"}], "runs": []})"
                                   << "-" << QStringList{"session.json", "missing field 'inputs'"};
        QTest::newRow("wrong format")
            << R"({"format": "other", "inputs": [], "outputs": [], "runs": []})"
            << "-" << QStringList{"session.json", "'format'", "\"other\""};
        QTest::newRow("newer version")
            << R"({"format": "koopman-session", "version": 2, "inputs": [], "outputs": [], "runs": []})"
            << "-" << QStringList{"session.json", "version 2"};
        QTest::newRow("bad sample_period")
            << R"({"sample_period": -1, "inputs": [{"name": "u"}], "outputs": [{"name": "y"}], "runs": []})"
            << "-" << QStringList{"session.json", "'sample_period'"};
        QTest::newRow("duplicate channel")
            << R"({"inputs": [{"name": "y"}], "outputs": [{"name": "y"}], "runs": []})"
            << "-" << QStringList{"channel name 'y'", "twice"};
        // A torn last line without its newline is dropped in any run (SafeInputTest); with
        // its newline it is an error in a complete run.
        QTest::newRow("torn line in a complete run")
            << runs(
                   R"([{"name": "a", "file": "runs/a.csv", "role": "train", "recording": {"complete": true}}])")
            << "t,u,y\n0,1,2\n0.1,2,3\n0.2,4\n" << QStringList{where, "row 4 (sample 2)", "2 fields"};
    }
    void errorsNameThePlace() {
        QFETCH(QString, json);
        QFETCH(QString, csv);
        QFETCH(QStringList, expected);
        QTemporaryDir dir;
        const fs::path folder = makeSession(dir, json.toStdString(), csv.toStdString());
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(folder); });
        QVERIFY2(!m.isEmpty(), "expected an InputError");
        qDebug("%s", qPrintable(m));
        for (const QString& part : expected)
            QVERIFY2(m.contains(part), qPrintable(m + "  [missing: " + part + "]"));
    }

    void constantTrainingChannelIsNamedByScaling() {
        QTemporaryDir dir;
        const fs::path folder =
            makeSession(dir, kwtest::sessionJson(kOneRun), "t,u,y\n0,3,2\n0.1,3,3\n0.2,3,1\n");
        const Session s = koopman::loadSession(folder); // loading is fine: nothing is scaled yet
        const QString m = kwtest::inputErrorOf([&] {
            (void)koopman::Scaling::fromParts(koopman::partsOf(s, koopman::PartRole::Train),
                                              s.inputs, s.outputs);
        });
        QVERIFY2(m.contains("input channel 'u'") && m.contains("constant"), qPrintable(m));
    }

    void inMemorySessionsWithMismatchedChannelsAreRefused() {
        QTemporaryDir dir;
        Session s = koopman::loadSession(makeSession(dir, kwtest::sessionJson(kOneRun), kGood));
        koopman::Run second = s.runs[0];
        second.name = "b";
        second.file = "runs/b.csv";
        second.u = koopman::Matrix::Ones(second.samples(), 2);
        s.runs.push_back(second);
        // Run 'a' is fine, so the session stays usable and 'b' is marked with its reason.
        koopman::Session checked = s;
        koopman::validateSession(checked);
        const QString m = QString::fromStdString(checked.runs[1].problem);
        QVERIFY2(m.contains("run 'b'") && m.contains("input data are 5 x 2") && m.contains("5 x 1"),
                 qPrintable(m));
        QVERIFY(checked.runs[0].usable());
        s.runs[1].u = koopman::Matrix::Ones(5, 1);
        s.runs[1].y(3, 0) = std::nan("");
        checked = s;
        koopman::validateSession(checked);
        const QString n = QString::fromStdString(checked.runs[1].problem);
        QVERIFY2(n.contains("run 'b'") && n.contains("row 5 (sample 3)") &&
                     n.contains("column 'y'") && n.contains("not a finite number"),
                 qPrintable(n));
        // Alone, a bad run refuses the session with its reason.
        s.runs.erase(s.runs.begin());
        const QString alone = kwtest::inputErrorOf([&] { koopman::validateSession(s); });
        QVERIFY2(alone.contains("run 'b'") && alone.contains("not a finite number"),
                 qPrintable(alone));
    }

    void medianFarFromNominalIsAWarning() {
        QTemporaryDir dir;
        // Steps of 0.2 s against a nominal 0.1 s.
        const Session s = koopman::loadSession(
            makeSession(dir, kwtest::sessionJson(kOneRun), "t,u,y\n0,1,2\n0.2,2,3\n0.4,1,1\n"));
        QCOMPARE(s.warnings.size(), std::size_t(1));
        const QString w = QString::fromStdString(s.warnings[0]);
        QVERIFY2(w.contains("0.2 s") && w.contains("5%") && w.contains("0.1 s"), qPrintable(w));
        KW_EXPECT_NEAR(koopman::medianSamplePeriod(s), 0.2, 1e-12);
    }

    void jitterIsCountedAndTheWorstStepNamed() {
        QTemporaryDir dir;
        // Steps: 0.1, 0.1, 0.13 (30% off), 0.1, 0.2 (100% off), 0.1; the median is 0.1.
        const Session s = koopman::loadSession(makeSession(
            dir, kwtest::sessionJson(kOneRun),
            "t,u,y\n0,1,2\n0.1,2,3\n0.2,1,1\n0.33,4,1\n0.43,2,2\n0.63,1,1\n0.73,0,0\n"));
        QCOMPARE(s.warnings.size(), std::size_t(1));
        const QString w = QString::fromStdString(s.warnings[0]);
        QVERIFY2(w.contains("2 of 6 steps") && w.contains("25%") && w.contains("run 'a'") &&
                     w.contains("sample 5"),
                 qPrintable(w));
        // Validating again replaces the sampling warnings instead of repeating them.
        Session again = s;
        koopman::validateSession(again);
        QCOMPARE(again.warnings, s.warnings);
    }

    void stepAcrossADeclaredGapIsNotJitter() {
        QTemporaryDir dir;
        const Session s = koopman::loadSession(makeSession(
            dir,
            kwtest::sessionJson(
                R"([{"name": "a", "file": "runs/a.csv", "role": "train", "gaps": [2]}])"),
            "t,u,y\n0,1,2\n0.1,2,3\n0.2,1,1\n0.9,4,1\n1,2,2\n1.1,1,1\n"));
        QVERIFY2(s.warnings.empty(), s.warnings.empty() ? "" : s.warnings[0].c_str());
    }

    void tornLastLineOfAnIncompleteRecordingIsDropped() {
        QTemporaryDir dir;
        const Session s = koopman::loadSession(makeSession(
            dir, kwtest::sessionJson(R"([{"name": "a", "file": "runs/a.csv", "role": "train",
                                   "recording": {"complete": false, "received": 4}}])"),
            "t,u,y\n0,1,2\n0.1,2,3\n0.2,4,1\n0.3,3"));
        QCOMPARE(s.runs[0].samples(), Eigen::Index(3));
        QCOMPARE(s.runs[0].y(2, 0), 1.0);
        QCOMPARE(s.warnings.size(), std::size_t(1));
        const QString w = QString::fromStdString(s.warnings[0]);
        QVERIFY2(w.contains("run 'a'") && w.contains("row 5") && w.contains("torn"), qPrintable(w));
        // Only the last line: a bad line further up is still an error.
        const QString m = kwtest::inputErrorOf([&] {
            (void)koopman::loadSession(makeSession(
                dir, kwtest::sessionJson(R"([{"name": "a", "file": "runs/a.csv", "role": "train",
                                       "recording": {"complete": false}}])"),
                "t,u,y\n0,1,2\n0.1,x,3\n0.2,4,1\n"));
        });
        QVERIFY2(m.contains("row 3 (sample 1)"), qPrintable(m));
    }

    void gapBeyondTheRowsOfAnIncompleteRecordingIsDropped() {
        QTemporaryDir dir;
        // The torn row 5 is dropped, so the gap after row 2 (K-1) no longer cuts anything.
        const Session s = koopman::loadSession(makeSession(
            dir, kwtest::sessionJson(R"([{"name": "a", "file": "runs/a.csv", "role": "train",
                                   "gaps": [0, 2], "recording": {"complete": false}}])"),
            "t,u,y\n0,1,2\n0.1,2,3\n0.2,4,1\n0.3,3"));
        QCOMPARE(s.runs[0].gaps, std::vector<std::size_t>{0});
        QCOMPARE(s.warnings.size(), std::size_t(2));
        QVERIFY2(QString::fromStdString(s.warnings[1]).contains("ignored gaps after row index 2"),
                 s.warnings[1].c_str());
    }

    void recordingThatHasNoSampleYetLoads() {
        QTemporaryDir dir;
        const Session s = koopman::loadSession(makeSession(
            dir, kwtest::sessionJson(R"([{"name": "a", "file": "runs/a.csv", "role": "train",
                                   "recording": {"complete": false}}])"),
            "t,u,y\n"));
        QCOMPARE(s.runs[0].samples(), Eigen::Index(0));
        QVERIFY(koopman::partsOf(s, koopman::PartRole::Train).empty());
    }
};

QTEST_GUILESS_MAIN(SessionValidationTest)
#include "SessionValidationTest.moc"
