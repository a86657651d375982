// The bad-input corpus (issue 12, docs/hardening.md): koopman-cli session, fit and predict on
// every malformed session, run file, .mat, saved model of tests/data/bad/ and on the cases
// generated here (FIFOs, symlinks to /dev/zero or out of the session, 200,000-level JSON,
// files over the size caps, a huge CSV line, .mat files written with libmatio). Each must
// exit non-zero with exactly one stderr line naming the file (and the place), without a
// signal and without hanging (the timeout is a hang detector, not a speed test).
#include "CliRunner.h"
#include "TestSupport.h"

#include "koopman/data/SafeInput.h"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QtTest>

#include <matio.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sys/stat.h>

namespace fs = std::filesystem;

namespace {

constexpr int kHangMs = 60000;

const char* kOneRunJson =
    R"({"format": "koopman-session", "version": 1, "name": "gen", "sample_period": 0.1,
 "inputs": [{"name": "u", "unit": "V"}], "outputs": [{"name": "y", "unit": "mm"}],
 "runs": [{"name": "a", "file": "runs/a.csv", "role": "train"}]})";

void writeText(const fs::path& file, const std::string& text) {
    fs::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << text;
}

/// A one-run session folder under `root` whose runs/a.csv is left for the caller.
fs::path oneRunSession(const fs::path& root, const std::string& name) {
    const fs::path folder = root / name;
    writeText(folder / "session.json", kOneRunJson);
    fs::create_directories(folder / "runs");
    return folder;
}

QString bad(const char* relative) {
    return QString::fromStdString((kwtest::dataDir() / "bad" / relative).string());
}

QString conformanceSession() {
    return QString::fromStdString(
        (kwtest::dataDir() / "conformance" / "pendulum-session").string());
}

QString legacyModel() {
    return QString::fromStdString(
        (kwtest::dataDir() / "legacy-models" / "klm-gaussian.MODEL.json").string());
}

void writeMat(const fs::path& file, bool wrongShape) {
    mat_t* mat = Mat_CreateVer(file.string().c_str(), nullptr, MAT_FT_MAT5);
    QVERIFY(mat);
    double values[6] = {0, 1, 2, 3, 4, 5};
    std::size_t dims[2] = {3, 2};
    if (wrongShape) {
        // train as a plain matrix, not cells or structs of t, u, y.
        matvar_t* train = Mat_VarCreate("train", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, values, 0);
        Mat_VarWrite(mat, train, MAT_COMPRESSION_NONE);
        Mat_VarFree(train);
        matvar_t* val = Mat_VarCreate("val", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, values, 0);
        Mat_VarWrite(mat, val, MAT_COMPRESSION_NONE);
        Mat_VarFree(val);
    } else {
        matvar_t* big = Mat_VarCreate("train", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, values, 0);
        Mat_VarWrite(mat, big, MAT_COMPRESSION_NONE);
        Mat_VarFree(big);
    }
    Mat_Close(mat);
}

} // namespace

class BadInputCorpusTest : public QObject {
    Q_OBJECT

    QTemporaryDir tmp_;
    fs::path root_;

    QString gen(const fs::path& relative) const {
        return QString::fromStdString((root_ / relative).string());
    }

private slots:
    void initTestCase() {
        if (!QFile::exists(QStringLiteral(KW_BIN_DIR) + QStringLiteral("/koopman-cli")))
            QSKIP("koopman-cli is not built");
        QVERIFY(tmp_.isValid());
        root_ = fs::path(tmp_.path().toStdString());

        // session.json: 200,000 nested arrays in an unknown key (SIGSEGV before), over the
        // size cap (sparse), a FIFO.
        writeText(root_ / "deep/session.json",
                  std::string(kOneRunJson).substr(0, std::string(kOneRunJson).size() - 1) +
                      ", \"x\": " + std::string(200000, '[') + std::string(200000, ']') + "}");
        writeText(root_ / "deep/runs/a.csv", "t,u,y\n0,1,2\n0.1,2,3\n");
        writeText(root_ / "huge/session.json", kOneRunJson);
        fs::resize_file(root_ / "huge/session.json", koopman::kMaxSessionJsonBytes + 1);
        fs::create_directories(root_ / "fifo-session");
        QVERIFY(::mkfifo((root_ / "fifo-session/session.json").c_str(), 0600) == 0);

        // Run files: a FIFO, /dev/zero, a symlink out of the session, runs/ linked out, a huge line.
        QVERIFY(::mkfifo((oneRunSession(root_, "run-fifo") / "runs/a.csv").c_str(), 0600) == 0);
        fs::create_symlink("/dev/zero", oneRunSession(root_, "run-devzero") / "runs/a.csv");
        fs::create_symlink("/dev/zero", root_ / "zero.csv");
        writeText(root_ / "outside/a.csv", "t,TOPSECRET,y\n0,1,2\n");
        fs::create_symlink(root_ / "outside/a.csv",
                           oneRunSession(root_, "run-symlink-out") / "runs/a.csv");
        fs::remove(oneRunSession(root_, "runs-dir-out") / "runs");
        fs::create_symlink(root_ / "outside", root_ / "runs-dir-out/runs");
        writeText(oneRunSession(root_, "run-huge-line") / "runs/a.csv",
                  "t,u,y\n0,1,2\n0.1," + std::string(2 << 20, '7') + ",3\n");

        // .mat: not a MAT file at all, truncated, wrong shapes, a FIFO.
        writeText(root_ / "garbage.mat", "MATLAB 5.0 MAT-file, but then nothing of it");
        writeMat(root_ / "wrong-shape.mat", true);
        writeMat(root_ / "whole.mat", false);
        {
            std::ifstream in(root_ / "whole.mat", std::ios::binary);
            std::string bytes((std::istreambuf_iterator<char>(in)), {});
            writeText(root_ / "truncated.mat", bytes.substr(0, 140));
        }
        QVERIFY(::mkfifo((root_ / "fifo.mat").c_str(), 0600) == 0);

        // Saved models from a real one: a number out of range, a matrix of the wrong shape,
        // nested too deep, a FIFO.
        std::ifstream in(legacyModel().toStdString());
        const std::string model((std::istreambuf_iterator<char>(in)), {});
        nlohmann::json m = nlohmann::json::parse(model);
        std::string big = m.dump(1);
        const std::size_t at = big.find("\"data\": [") + 9;
        big.replace(at, big.find(',', at) - at, "1e999");
        writeText(root_ / "model-1e999.json", big);
        m["model"]["A"]["rows"] = 3;
        writeText(root_ / "model-wrong-shape.json", m.dump(1));
        m = nlohmann::json::parse(model);
        m["scaling"] = "not a scaling";
        writeText(root_ / "model-wrong-type.json", m.dump(1));
        writeText(root_ / "model-deep.json", "{\"x\": " + std::string(100, '[') + "}");
        QVERIFY(::mkfifo((root_ / "model-fifo.json").c_str(), 0600) == 0);
    }

    void sessionAndFitRefuseEachInOneLine_data() {
        QTest::addColumn<QString>("path");
        QTest::addColumn<QStringList>("extra");   // after the path (CSV columns)
        QTest::addColumn<QStringList>("expected"); // stderr must contain each
        const QStringList none;
        const auto run = [&](const char* folder, QStringList expected) {
            QTest::newRow(folder) << bad(folder) << none
                                  << (QStringList{QString(folder) + "/runs/a.csv", "run 'a'"} + expected);
        };
        run("run-nan", {"row 3 (sample 1)", "column 'u'", "NaN"});
        run("run-inf", {"row 3 (sample 1)", "column 'y'", "infinite"});
        run("run-1e309", {"row 3 (sample 1)", "column 'u'", "out of the range"});
        run("run-duplicate-channel", {"column 'u' appears twice"});
        run("run-missing-channel", {"header 't,u'", "2 columns"});
        run("run-clock-repeats", {"row 4 (sample 2)", "column 't'", "does not increase"});
        run("run-clock-backwards", {"row 4 (sample 2)", "does not increase"});
        run("run-truncated-row", {"row 4 (sample 2)", "2 fields"});
        run("run-header-only", {"no data rows"});
        run("run-control-char-name", {"column 2 is 'u\\x1B]0;pwned\\x07'"});
        run("run-non-utf8-name", {"column 2 is 'u\\xFF\\xFE'"});
        const auto session = [&](const char* folder, QStringList expected) {
            QTest::newRow(folder) << bad(folder) << none
                                  << (QStringList{QString(folder) + "/session.json"} + expected);
        };
        session("session-truncated", {"not valid JSON", "line 1"});
        session("session-wrong-types", {"field 'inputs' must be a list"});
        session("session-runs-not-list", {"'runs'"});
        session("session-channel-comma", {"inputs[0]", "'a,b'", "comma"});
        session("session-sample-period-1e999", {"line 2", "'1e999' is out of the range"});

        QTest::newRow("deep") << gen("deep") << none
                              << QStringList{"deep/session.json: line 3", "nested deeper than 64"};
        QTest::newRow("huge") << gen("huge") << none
                              << QStringList{"huge/session.json", "more than the 64 MiB"};
        QTest::newRow("fifo-session") << gen("fifo-session") << none
                                      << QStringList{"fifo-session/session.json", "FIFO"};
        QTest::newRow("run-fifo") << gen("run-fifo") << none
                                  << QStringList{"run-fifo/runs/a.csv", "run 'a'", "FIFO"};
        // Linked from a session, /dev/zero lies outside it; opened as a plain CSV it is a device.
        QTest::newRow("run-devzero")
            << gen("run-devzero") << none
            << QStringList{"run-devzero/session.json", "run 'a'", "outside the session folder"};
        QTest::newRow("csv-devzero") << gen("zero.csv") << QStringList{"--inputs", "u", "--outputs", "y"}
                                     << QStringList{"zero.csv: is a character device"};
        QTest::newRow("run-symlink-out")
            << gen("run-symlink-out") << none
            << QStringList{"run-symlink-out/session.json", "run 'a'", "outside the session folder"};
        QTest::newRow("runs-dir-out")
            << gen("runs-dir-out") << none
            << QStringList{"runs-dir-out/session.json", "run 'a'", "outside the session folder"};
        QTest::newRow("run-huge-line")
            << gen("run-huge-line") << none
            << QStringList{"run-huge-line/runs/a.csv", "row 3 (sample 1)", "column 'u'", "\xE2\x80\xA6'"};
        QTest::newRow("garbage.mat") << gen("garbage.mat") << none
                                     << QStringList{"garbage.mat", "not a MATLAB"};
        QTest::newRow("truncated.mat") << gen("truncated.mat") << none
                                       << QStringList{"truncated.mat"};
        QTest::newRow("wrong-shape.mat") << gen("wrong-shape.mat") << none
                                         << QStringList{"wrong-shape.mat", "train"};
        QTest::newRow("fifo.mat") << gen("fifo.mat") << none
                                  << QStringList{"fifo.mat", "FIFO"};
        QTest::newRow("csv non-UTF-8 column")
            << bad("run-non-utf8-name/runs/a.csv")
            << QStringList{"--inputs", "u", "--outputs", "y"}
            << QStringList{"runs/a.csv", "no column 'u'", "u\\xFF\\xFE"};
    }
    void sessionAndFitRefuseEachInOneLine() {
        QFETCH(QString, path);
        QFETCH(QStringList, extra);
        QFETCH(QStringList, expected);
        const QList<QStringList> commands{
            QStringList{"session", path} + extra,
            QStringList{"fit", path, "--model", "linear", "--basis", "monomial", "--degree", "1"} +
                extra};
        for (const QStringList& args : commands) {
            const kwtest::CliRun r = kwtest::runKoopmanCli(args, kHangMs);
            const QString what = args.first() + ": " + r.err;
            QVERIFY2(!r.timedOut, qPrintable("hung: " + what));
            QVERIFY2(!r.crashed, qPrintable("crashed: " + what));
            QVERIFY2(r.exitCode != 0, qPrintable("exit 0: " + what));
            QVERIFY2(r.errLines().size() == 1, qPrintable("not one line: " + what));
            for (const QString& part : expected)
                QVERIFY2(r.err.contains(part), qPrintable(what + "  [missing: " + part + "]"));
            QVERIFY2(!r.err.contains("TOPSECRET"), qPrintable(what));
            QVERIFY2(!r.err.contains("json.exception"), qPrintable(what));
        }
    }

    void predictRefusesEachModelInOneLine_data() {
        QTest::addColumn<QString>("model");
        QTest::addColumn<QStringList>("expected");
        QTest::newRow("1e999") << gen("model-1e999.json")
                               << QStringList{"model-1e999.json: line", "'1e999' is out of the range"};
        QTest::newRow("wrong shape") << gen("model-wrong-shape.json")
                                     << QStringList{"model-wrong-shape.json", "field 'model'"};
        QTest::newRow("wrong type") << gen("model-wrong-type.json")
                                    << QStringList{"model-wrong-type.json", "scaling: not a JSON object"};
        QTest::newRow("deep") << gen("model-deep.json")
                              << QStringList{"model-deep.json: line 1", "nested deeper"};
        QTest::newRow("fifo") << gen("model-fifo.json") << QStringList{"model-fifo.json", "FIFO"};
        QTest::newRow("committed 1e999")
            << bad("models/number-1e999.json")
            << QStringList{"models/number-1e999.json: line 2", "'1e999' is out of the range"};
        QTest::newRow("truncated") << bad("models/truncated.json")
                                   << QStringList{"models/truncated.json", "not valid JSON"};
        QTest::newRow("format not a string")
            << bad("models/format-not-string.json")
            << QStringList{"models/format-not-string.json", "'format' must be a string"};
        QTest::newRow("not an object") << bad("models/not-an-object.json")
                                       << QStringList{"models/not-an-object.json", "object"};
    }
    void predictRefusesEachModelInOneLine() {
        QFETCH(QString, model);
        QFETCH(QStringList, expected);
        const kwtest::CliRun r =
            kwtest::runKoopmanCli({"predict", model, conformanceSession()}, kHangMs);
        QVERIFY2(!r.timedOut, qPrintable("hung: " + r.err));
        QVERIFY2(!r.crashed, qPrintable("crashed: " + r.err));
        QVERIFY2(r.exitCode != 0, qPrintable("exit 0: " + r.err));
        QVERIFY2(r.errLines().size() == 1, qPrintable("not one line: " + r.err));
        for (const QString& part : expected)
            QVERIFY2(r.err.contains(part), qPrintable(r.err + "  [missing: " + part + "]"));
        QVERIFY2(!r.err.contains("json.exception"), qPrintable(r.err));
    }

    void sessionWithOneBadRunOpensAndSaysWhy() {
        // The conformance session plus a third run whose clock goes backwards.
        const fs::path folder = root_ / "one-bad";
        fs::copy(conformanceSession().toStdString(), folder, fs::copy_options::recursive);
        std::ifstream in(folder / "session.json");
        nlohmann::json s = nlohmann::json::parse(in);
        s["runs"].push_back({{"name", "late"}, {"file", "runs/late.csv"}, {"role", "test"}});
        writeText(folder / "session.json", s.dump(2));
        writeText(folder / "runs/late.csv", "t,u1,u2,y\n0,0,0,0\n0.05,1,1,1\n0.02,1,1,1\n");
        const kwtest::CliRun j = kwtest::runKoopmanCli({"session", gen("one-bad"), "--json"});
        QVERIFY2(j.exitCode == 0, qPrintable(j.err));
        const nlohmann::json doc = nlohmann::json::parse(j.out.toStdString());
        QCOMPARE(doc["runs"].size(), std::size_t(3));
        QCOMPARE(doc["runs"][0]["usable"], nlohmann::json(true));
        QVERIFY(doc["runs"][0]["problem"].is_null());
        QCOMPARE(doc["runs"][2]["usable"], nlohmann::json(false));
        const std::string problem = doc["runs"][2]["problem"].get<std::string>();
        QVERIFY2(problem.find("runs/late.csv: run 'late', row 4 (sample 2), column 't'") !=
                     std::string::npos,
                 problem.c_str());
        QVERIFY2(j.err.contains("warning: unusable run: ") && j.err.contains("run 'late'"),
                 qPrintable(j.err));
        const kwtest::CliRun text = kwtest::runKoopmanCli({"session", gen("one-bad")});
        QVERIFY2(text.exitCode == 0, qPrintable(text.err));
        QVERIFY2(text.out.contains("UNUSABLE: ") && text.out.contains("does not increase"),
                 qPrintable(text.out));
        // The other runs still fit.
        const kwtest::CliRun fit = kwtest::runKoopmanCli(
            {"fit", gen("one-bad"), "--model", "linear", "--basis", "monomial", "--degree", "1",
             "--json"});
        QVERIFY2(fit.exitCode == 0, qPrintable(fit.err));
        QVERIFY(nlohmann::json::parse(fit.out.toStdString())["test"]["nrmse"].is_number());
    }

    void pluginLoaderDebugLinesStayOff() {
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("QT_DEBUG_PLUGINS"), QStringLiteral("1"));
        const kwtest::CliRun r = kwtest::runKoopmanCli({"session", conformanceSession()}, kHangMs,
                                                       true, env);
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QVERIFY2(!r.err.contains("qt.core.plugin"), qPrintable(r.err.left(2000)));
        QVERIFY2(r.err.isEmpty(), qPrintable(r.err.left(2000)));
    }
};

QTEST_GUILESS_MAIN(BadInputCorpusTest)
#include "BadInputCorpusTest.moc"
