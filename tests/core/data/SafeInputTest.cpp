// The readers' guards (docs/hardening.md): JSON depth and number caps, regular files only,
// no symlink out of a session, one bad run leaves the session open, names printable in
// messages. Every case here crashed, hung, read outside a session or refused a whole
// session before (issue 12).
#include "SessionFixtures.h"
#include "TestSupport.h"

#include "koopman/data/Part.h"
#include "koopman/data/SafeInput.h"
#include "koopman/data/SessionIo.h"

#include <QElapsedTimer>
#include <QTemporaryDir>

#include <sys/stat.h>

namespace fs = std::filesystem;
using koopman::Session;

namespace {

const std::string kGood = "t,u,y\n0,1,2\n0.1,2,3\n0.2,4,1\n0.3,3,5\n0.4,0,4\n";
const std::string kTwoRuns = R"([{"name": "good", "file": "runs/good.csv", "role": "train"},
                                 {"name": "bad", "file": "runs/bad.csv", "role": "test"}])";

fs::path root(const QTemporaryDir& dir) { return fs::path(dir.path().toStdString()); }

/// A session of runs "good" (kGood) and "bad" (badCsv, or nothing when it is "-").
fs::path twoRunSession(const QTemporaryDir& dir, const std::string& badCsv) {
    const fs::path folder = root(dir) / "s";
    kwtest::writeText(folder / "session.json", kwtest::sessionJson(kTwoRuns));
    kwtest::writeText(folder / "runs/good.csv", kGood);
    if (badCsv != "-")
        kwtest::writeText(folder / "runs/bad.csv", badCsv);
    return folder;
}

std::string nested(int levels) {
    return std::string(std::size_t(levels), '[') + std::string(std::size_t(levels), ']');
}

} // namespace

class SafeInputTest : public QObject {
    Q_OBJECT
private slots:
    void printableEscapesControlAndBadBytes() {
        QCOMPARE(koopman::printable("run\nfake: ok"), std::string("run\\nfake: ok"));
        QCOMPARE(koopman::printable("a\tb\rc\x1b[2J"), std::string("a\\tb\\rc\\x1B[2J"));
        QCOMPARE(koopman::printable("bad\xff\xfe"), std::string("bad\\xFF\\xFE"));
        QCOMPARE(koopman::printable("C1 \xc2\x9b"), std::string("C1 \\xC2\\x9B"));
        QCOMPARE(koopman::printable("Druck \xc3\xa4 \xe2\x80\x94 ok"),
                 std::string("Druck \xc3\xa4 \xe2\x80\x94 ok")); // UTF-8 passes
        const std::string once = koopman::printable("x\ny\x01");
        QCOMPARE(koopman::printable(once), once);
        QCOMPARE(koopman::printable(std::string(500, 'a'), 10), std::string(10, 'a') + "\xE2\x80\xA6");
    }

    void printableEscapesUnicodeLineBreaksAndBidiControls() {
        // U+2028 breaks a line in many terminals and log viewers; U+202E reverses the rest of
        // the message ("run\u202Elmth.exe" shows as "runexe.html").
        QCOMPARE(koopman::printable("a\xe2\x80\xa8" "b"), std::string("a\\xE2\\x80\\xA8b"));
        QCOMPARE(koopman::printable("a\xe2\x80\xa9" "b"), std::string("a\\xE2\\x80\\xA9b"));
        QCOMPARE(koopman::printable("run\xe2\x80\xae" "lmth"), std::string("run\\xE2\\x80\\xAElmth"));
        QCOMPARE(koopman::printable("x\xe2\x81\xa6" "y"), std::string("x\\xE2\\x81\\xA6y"));
        QCOMPARE(koopman::printable("x\xe2\x80\x8f" "y"), std::string("x\\xE2\\x80\\x8Fy"));
        QCOMPARE(koopman::printable("x\xd8\x9c" "y"), std::string("x\\xD8\\x9Cy"));
        // Their neighbours are ordinary punctuation and pass: U+2026 (…) and U+2070 (⁰).
        QCOMPARE(koopman::printable("\xe2\x80\xa6\xe2\x81\xb0"), std::string("\xe2\x80\xa6\xe2\x81\xb0"));
    }

    void deepJsonIsRefusedWithoutRecursion() {
        // 200,000 levels in an unknown key of session.json crashed every command (SIGSEGV).
        QTemporaryDir dir;
        const fs::path folder = root(dir) / "s";
        kwtest::writeText(folder / "session.json",
                          kwtest::sessionJson("[]", ", \"deep\": " + nested(200000)));
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(folder); });
        QVERIFY2(m.contains("session.json: line 4, column"), qPrintable(m));
        QVERIFY2(m.contains("nested deeper than 64 levels"), qPrintable(m));
        // 64 levels are fine; brackets inside strings do not count.
        const std::string ok = nested(63) + "";
        (void)koopman::parseJsonDocument("{\"a\": " + ok + ", \"s\": \"" + std::string(100, '[') +
                                             "\"}",
                                         "x.json");
    }

    void outOfRangeNumberNamesFileAndPlace() {
        const QString m = kwtest::inputErrorOf(
            [] { (void)koopman::parseJsonDocument("{\n  \"A\": [1, 1e999]\n}", "model.json"); });
        QVERIFY2(m == "model.json: line 2, column 12: number '1e999' is out of the range of a double",
                 qPrintable(m));
        const QString syntax =
            kwtest::inputErrorOf([] { (void)koopman::parseJsonDocument("{\"a\": ", "m.json"); });
        QVERIFY2(syntax.startsWith("m.json: not valid JSON (parse error at line 1"),
                 qPrintable(syntax));
        QVERIFY2(!syntax.contains("json.exception"), qPrintable(syntax));
    }

    void fifoRunFileDoesNotBlock() {
        QTemporaryDir dir;
        const fs::path folder = twoRunSession(dir, "-");
        QVERIFY(::mkfifo((folder / "runs/bad.csv").c_str(), 0600) == 0);
        QElapsedTimer clock;
        clock.start();
        const Session s = koopman::loadSession(folder); // hung forever before
        QVERIFY(clock.elapsed() < 10000);
        QVERIFY(s.runs[0].usable());
        QVERIFY2(s.runs[1].problem.find("FIFO") != std::string::npos &&
                     s.runs[1].problem.find("not a regular file") != std::string::npos,
                 s.runs[1].problem.c_str());
        // A session.json that is a FIFO is refused the same way.
        const fs::path other = root(dir) / "p";
        fs::create_directories(other);
        QVERIFY(::mkfifo((other / "session.json").c_str(), 0600) == 0);
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(other); });
        QVERIFY2(m.contains("session.json: is a FIFO"), qPrintable(m));
        // A plain CSV or .mat session that is a FIFO.
        QVERIFY(::mkfifo((other / "x.csv").c_str(), 0600) == 0);
        QVERIFY(kwtest::inputErrorOf([&] {
                    (void)koopman::loadSession(other / "x.csv", {{"u"}, {"y"}});
                }).contains("not a regular file"));
        QVERIFY(::mkfifo((other / "x.mat").c_str(), 0600) == 0);
        QVERIFY(kwtest::inputErrorOf([&] { (void)koopman::loadSession(other / "x.mat"); })
                    .contains("not a regular file"));
    }

    void deviceRunFileIsRefused() {
        // A run file symlinked to /dev/zero ate 2 GB in 20 s. Linked from a session it is
        // outside the folder; opened as a plain CSV it is a device.
        QTemporaryDir dir;
        const fs::path folder = twoRunSession(dir, "-");
        fs::create_symlink("/dev/zero", folder / "runs/bad.csv");
        const Session s = koopman::loadSession(folder);
        QVERIFY2(s.runs[1].problem.find("leads outside the session folder") != std::string::npos,
                 s.runs[1].problem.c_str());
        fs::create_symlink("/dev/zero", root(dir) / "zero.csv");
        const QString m = kwtest::inputErrorOf(
            [&] { (void)koopman::loadSession(root(dir) / "zero.csv", {{"u"}, {"y"}}); });
        QVERIFY2(m.contains("zero.csv: is a character device, not a regular file"), qPrintable(m));
    }

    void oversizedFileIsRefusedBeforeReading() {
        QTemporaryDir dir;
        const fs::path folder = twoRunSession(dir, "t,u,y\n");
        fs::resize_file(folder / "runs/bad.csv", koopman::kMaxRunFileBytes + 1); // sparse
        const Session s = koopman::loadSession(folder);
        QVERIFY2(s.runs[1].problem.find("more than the 1024 MiB") != std::string::npos,
                 s.runs[1].problem.c_str());
        kwtest::writeText(root(dir) / "big.json", "{}");
        fs::resize_file(root(dir) / "big.json", koopman::kMaxSessionJsonBytes + 1);
        QVERIFY(kwtest::inputErrorOf([&] {
                    (void)koopman::readJsonFile(root(dir) / "big.json",
                                                koopman::kMaxSessionJsonBytes, "big.json");
                }).contains("big.json: is 67108865 bytes, more than the 64 MiB"));
    }

    void symlinkOutOfTheSessionIsRefusedWithoutEchoingTheFile() {
        QTemporaryDir dir;
        kwtest::writeText(root(dir) / "secret.txt", "t,TOPSECRET,y\n0,1,2\n");
        const fs::path folder = twoRunSession(dir, "-");
        fs::create_symlink(root(dir) / "secret.txt", folder / "runs/bad.csv");
        const Session s = koopman::loadSession(folder);
        const std::string& p = s.runs[1].problem;
        QVERIFY2(p.find("leads outside the session folder") != std::string::npos, p.c_str());
        QVERIFY2(p.find("TOPSECRET") == std::string::npos, p.c_str());
        // runs/ itself linked out of the folder.
        QTemporaryDir dir2;
        const fs::path f2 = root(dir2) / "s";
        kwtest::writeText(f2 / "session.json",
                          kwtest::sessionJson(R"([{"name": "a", "file": "runs/a.csv", "role": "train"}])"));
        kwtest::writeText(root(dir2) / "elsewhere/a.csv", "t,TOPSECRET\n");
        fs::create_symlink(root(dir2) / "elsewhere", f2 / "runs");
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(f2); });
        QVERIFY2(m.contains("run 'a'") && m.contains("leads outside the session folder"),
                 qPrintable(m));
        QVERIFY2(!m.contains("TOPSECRET"), qPrintable(m));
        // A symlink that stays inside the folder is fine.
        QTemporaryDir dir3;
        const fs::path f3 = twoRunSession(dir3, "-");
        fs::create_symlink("good.csv", f3 / "runs/bad.csv");
        QVERIFY(koopman::loadSession(f3).runs[1].usable());
    }

    void oneBadRunLeavesTheSessionOpen_data() {
        QTest::addColumn<QString>("csv");
        QTest::addColumn<QStringList>("expected");
        QTest::newRow("clock repeats") << "t,u,y\n0,1,2\n0.1,2,3\n0.1,3,4\n"
                                       << QStringList{"row 4 (sample 2)", "does not increase"};
        QTest::newRow("clock backwards") << "t,u,y\n0,1,2\n0.2,2,3\n0.1,3,4\n"
                                         << QStringList{"row 4 (sample 2)", "does not increase"};
        QTest::newRow("channel t twice") << "t,t,y\n0,1,2\n0.1,2,3\n"
                                         << QStringList{"column 't' appears twice"};
        QTest::newRow("channel duplicated") << "t,y,y\n0,1,2\n0.1,2,3\n"
                                            << QStringList{"column 'y' appears twice"};
        QTest::newRow("channel a,b") << "t,a,b,y\n0,1,2,3\n0.1,2,3,4\n"
                                     << QStringList{"header 't,a,b,y'", "column 2 is 'a' where 'u'"};
        QTest::newRow("NaN") << "t,u,y\n0,1,2\n0.1,NaN,3\n"
                             << QStringList{"row 3 (sample 1)", "column 'u'", "NaN"};
        QTest::newRow("Inf") << "t,u,y\n0,1,2\n0.1,2,inf\n"
                             << QStringList{"row 3 (sample 1)", "column 'y'", "infinite"};
        QTest::newRow("1e308 overflow")
            << "t,u,y\n0,1,2\n0.1,2,1e309\n" << QStringList{"row 3 (sample 1)", "out of the range"};
        QTest::newRow("truncated to the header") << "t,u,y\n" << QStringList{"no data rows"};
        QTest::newRow("empty") << "" << QStringList{"empty file"};
        QTest::newRow("control-char header")
            << "t,u\x1b[31m,y\n0,1,2\n"
            << QStringList{"column 2 is 'u\\x1B[31m'"};
        QTest::newRow("missing file") << "-" << QStringList{"runs/bad.csv", "not found"};
    }
    void oneBadRunLeavesTheSessionOpen() {
        QFETCH(QString, csv);
        QFETCH(QStringList, expected);
        QTemporaryDir dir;
        const fs::path folder = twoRunSession(dir, csv.toStdString());
        Session s;
        try {
            s = koopman::loadSession(folder); // refused the whole session before
        } catch (const koopman::InputError& e) {
            QFAIL(e.what());
        }
        QVERIFY(s.runs[0].usable());
        QCOMPARE(s.runs[0].samples(), koopman::Index(5));
        const QString problem = QString::fromStdString(s.runs[1].problem);
        QVERIFY(!s.runs[1].usable());
        QVERIFY2(problem.contains("runs/bad.csv: run 'bad'"), qPrintable(problem));
        for (const QString& part : expected)
            QVERIFY2(problem.contains(part), qPrintable(problem + "  [missing: " + part + "]"));
        QVERIFY2(!problem.contains('\n'), qPrintable(problem));
        QCOMPARE(s.runs[1].samples(), koopman::Index(0));
        QCOMPARE(s.runs[1].u.cols(), koopman::Index(1));
        // The good run is all there is to fit on; the warning says which run is out.
        QCOMPARE(koopman::partsOf(s, koopman::PartRole::Train).size(), std::size_t(1));
        QVERIFY(koopman::partsOf(s, koopman::PartRole::Test).empty());
        bool warned = false;
        for (const std::string& w : s.warnings)
            warned = warned || (w.rfind("unusable run: ", 0) == 0 && w.find("'bad'") != std::string::npos);
        QVERIFY(warned);
    }

    void sessionWithoutAUsableRunIsRefusedWithTheRunsReason() {
        QTemporaryDir dir;
        const fs::path folder = root(dir) / "s";
        kwtest::writeText(folder / "session.json",
                          kwtest::sessionJson(R"([{"name": "a", "file": "runs/a.csv", "role": "train"},
                                                  {"name": "b", "file": "runs/b.csv", "role": "test"}])"));
        kwtest::writeText(folder / "runs/a.csv", "t,u,y\n0,1,2\n0,2,3\n");
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(folder); });
        QVERIFY2(m.contains("runs/a.csv: run 'a', row 3 (sample 1), column 't'") &&
                     m.contains("(and the session's 1 other run is unusable too)"),
                 qPrintable(m));
    }

    void tornLastLineIsNeverASample() {
        // Cut inside a number ("4.2" of "4.25"), no newline: it parses, but is not a sample.
        QTemporaryDir dir;
        const fs::path folder = twoRunSession(dir, "t,u,y\n0,1,2\n0.1,2,3\n0.2,3,4.2");
        const Session s = koopman::loadSession(folder);
        QCOMPARE(s.runs[1].samples(), koopman::Index(2));
        bool warned = false;
        for (const std::string& w : s.warnings)
            warned = warned || (w.find("runs/bad.csv: run 'bad', row 4 (sample 2)") != std::string::npos &&
                                w.find("torn line is never a sample") != std::string::npos);
        QVERIFY(warned);
    }

    void channelNamesThatCanNotBeColumnsAreRefused_data() {
        QTest::addColumn<QString>("inputs");
        QTest::addColumn<QString>("expected");
        QTest::newRow("comma") << R"([{"name": "a,b"}])" << "inputs[0]: channel name 'a,b' holds a comma";
        QTest::newRow("newline") << R"([{"name": "a\nfake"}])" << "inputs[0]: channel name 'a\\nfake'";
        QTest::newRow("named t") << R"([{"name": "t"}])" << "channel name 't' is used twice (or is the time column 't')";
        QTest::newRow("twice") << R"([{"name": "u"}, {"name": "u"}])" << "channel name 'u' is used twice";
    }
    void channelNamesThatCanNotBeColumnsAreRefused() {
        QFETCH(QString, inputs);
        QFETCH(QString, expected);
        QTemporaryDir dir;
        const fs::path folder = root(dir) / "s";
        kwtest::writeText(folder / "session.json",
                          R"({"inputs": )" + inputs.toStdString() +
                              R"(, "outputs": [{"name": "y"}], "runs": []})");
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(folder); });
        QVERIFY2(m.contains(QString::fromStdString(folder.string())) && m.contains(expected),
                 qPrintable(m));
        QVERIFY2(!m.contains('\n'), qPrintable(m));
    }

    void controlCharactersInNamesGiveOneLine() {
        QTemporaryDir dir;
        const fs::path folder = root(dir) / "s";
        kwtest::writeText(folder / "session.json",
                          kwtest::sessionJson(R"([{"name": "r\nkoopman-cli session: ok", "file": "runs/a.csv", "role": "bogus"}])"));
        const QString m = kwtest::inputErrorOf([&] { (void)koopman::loadSession(folder); });
        QVERIFY2(m.contains("run 'r\\nkoopman-cli session: ok'") && !m.contains('\n'),
                 qPrintable(m));
    }
};

QTEST_GUILESS_MAIN(SafeInputTest)
#include "SafeInputTest.moc"
