// `koopman-cli sweep` end to end: --json prints one document with one result per cell,
// --report writes the folder and prints its path, every bad value is one line on stderr
// naming the option, with exit code 2.
#include "TestSupport.h"

#include <QDir>
#include <QFileInfo>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <nlohmann/json.hpp>

namespace {

struct Run {
    int code = -1;
    QByteArray out;
    QByteArray err;
};

QString cli() { return QStringLiteral(KW_BIN_DIR "/koopman-cli"); }
QString session() {
    return QString::fromStdString((kwtest::dataDir() / "conformance" / "pendulum-session").string());
}

Run sweep(QStringList args) {
    QProcess p;
    // Qt warns on stderr when the offscreen platform finds no XDG_RUNTIME_DIR (CI
    // containers); give it one so stderr holds only what the command says.
    static QTemporaryDir runtime;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    if (!env.contains("XDG_RUNTIME_DIR"))
        env.insert("XDG_RUNTIME_DIR", runtime.path());
    p.setProcessEnvironment(env);
    p.setProgram(cli());
    p.setArguments(QStringList{"sweep", session(), "--plugin-dir", KW_PLUGIN_DIR, "--quiet"} + args);
    p.start();
    p.waitForFinished(120000);
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1, p.readAllStandardOutput(),
            p.readAllStandardError()};
}

} // namespace

class SweepCliTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        if (!QFileInfo::exists(cli()))
            QSKIP("koopman-cli is not built");
        if (!QFileInfo::exists(QStringLiteral(KW_PLUGIN_DIR)))
            QSKIP("the plugins are not built");
    }

    void jsonHasOneResultPerCell() {
        const Run r = sweep({"--bases", "monomial", "--models", "linear", "--degrees", "1-2",
                             "--baseline", "ssm", "--jobs", "2", "--json"});
        QVERIFY2(r.code == 0, r.err.constData());
        const auto j = nlohmann::json::parse(r.out.toStdString());
        QCOMPARE(j["results"].size(), std::size_t(3));
        int best = 0;
        for (const auto& cell : j["results"])
            if (cell["model"] == "linear" && cell["best"].get<bool>())
                ++best;
        QCOMPARE(best, 1);
        QCOMPARE(j["results"][2]["model"].get<std::string>(), std::string("ssm"));
        QVERIFY(j["results"][0].contains("improvement_over_ssm"));
    }

    void reportPathIsPrinted() {
        QTemporaryDir dir;
        const QString folder = dir.filePath("rep");
        const Run r = sweep({"--bases", "monomial", "--models", "linear", "--degrees", "1",
                             "--report", folder});
        QVERIFY2(r.code == 0, r.err.constData());
        QVERIFY(r.out.contains("report: " + QDir(folder).absolutePath().toUtf8()));
        QVERIFY(r.out.contains("basis"));  // the readable table
        QVERIFY(QFileInfo::exists(folder + "/tables.md"));
        QVERIFY(QFileInfo::exists(folder + "/fig-prediction-nrmse-d1.png"));
    }

    void aRidgeGridGetsItsPathFigure() {
        QTemporaryDir dir;
        const QString folder = dir.filePath("rep");
        const Run r = sweep({"--bases", "monomial,hermite", "--models", "linear,nonlinear",
                             "--degrees", "1-2", "--ridges", "0,1e-6,1e-2", "--baseline", "ssm",
                             "--report", folder, "--json"});
        QVERIFY2(r.code == 0, r.err.constData());
        const auto j = nlohmann::json::parse(r.out.toStdString());
        QCOMPARE(j["results"].size(), std::size_t(2 * 2 * 2 * 3 + 1));
        QCOMPARE(j["request"]["ridges"], nlohmann::json::parse("[0, 1e-6, 1e-2]"));
        QCOMPARE(j["results"][1]["ridge"].get<double>(), 1e-6);
        QVERIFY(QFileInfo::exists(folder + "/fig-ridge-path-d1.png"));
        QVERIFY(QFileInfo::exists(folder + "/fig-ridge-path-d1.pdf"));
        QVERIFY(QFileInfo(folder + "/fig-ridge-path-d1.png").size() > 5000);
    }

    void noRidgeGridNoPathFigure() {
        QTemporaryDir dir;
        const QString folder = dir.filePath("rep");
        const Run r = sweep({"--bases", "monomial", "--models", "linear", "--degrees", "1",
                             "--report", folder});
        QVERIFY2(r.code == 0, r.err.constData());
        QVERIFY(!QFileInfo::exists(folder + "/fig-ridge-path-d1.png"));
    }

    void badValuesNameTheOption_data() {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("named");
        const QStringList ok{"--bases", "monomial", "--models", "linear", "--degrees", "1-2"};
        const auto with = [&](const QString& opt, const QString& value) {
            QStringList a = ok;
            const int i = a.indexOf(opt);
            if (i >= 0)
                a[i + 1] = value;
            else
                a << opt << value;
            return a;
        };
        QTest::newRow("degrees reversed") << with("--degrees", "3-1") << "--degrees";
        QTest::newRow("degrees text") << with("--degrees", "two") << "--degrees";
        QTest::newRow("unknown basis") << with("--bases", "monomial,nope") << "--bases";
        QTest::newRow("unknown model") << with("--models", "quantum") << "--models";
        QTest::newRow("validation 1.5") << with("--validation", "1.5") << "--validation";
        QTest::newRow("validation 0") << with("--validation", "0") << "--validation";
        QTest::newRow("jobs 0") << with("--jobs", "0") << "--jobs";
        QTest::newRow("memory") << with("--max-memory", "lots") << "--max-memory";
        QTest::newRow("delays") << with("--delays", "2-1") << "--delays";
        QTest::newRow("baseline with basis") << with("--baseline", "linear") << "--baseline";
        QTest::newRow("horizon") << with("--horizon", "-3") << "--horizon";
        QTest::newRow("ridges negative") << with("--ridges", "0,-1e-3") << "--ridges";
        QTest::newRow("ridges text") << with("--ridges", "0,small") << "--ridges";
        QTest::newRow("ridges repeated") << with("--ridges", "1e-3,0.001") << "--ridges";
        QTest::newRow("ridge and ridges") << (with("--ridges", "0,1") << "--ridge" << "1")
                                          << "--ridges";
        QTest::newRow("missing degrees") << QStringList{"--bases", "monomial", "--models", "linear"}
                                         << "--degrees";
    }
    void badValuesNameTheOption() {
        QFETCH(QStringList, args);
        QFETCH(QString, named);
        const Run r = sweep(args);
        QCOMPARE(r.code, 2);
        const QString err = QString::fromUtf8(r.err).trimmed();
        QVERIFY2(err.contains(named), qPrintable(err));
        QCOMPARE(err.count(QLatin1Char('\n')), 0);
        QVERIFY(r.out.isEmpty());
    }
};

QTEST_GUILESS_MAIN(SweepCliTest)
#include "SweepCliTest.moc"
