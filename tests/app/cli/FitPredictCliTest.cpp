// koopman-cli fit and predict end to end (QProcess on the built binary): fit --json equals
// runFit, bad arguments give one stderr line naming the argument and a non-zero exit, and a
// saved model predicts the fit's test NRMSE again.
#include "TestSupport.h"

#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/FitRunner.h"
#include "registry/PluginRegistry.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <nlohmann/json.hpp>

#include <fstream>

namespace {

struct CliResult {
    int exitCode = -1;
    QString out;
    QString err;
};

QString sessionDir() {
    return QString::fromStdString((kwtest::dataDir() / "conformance" / "pendulum-session").string());
}

CliResult runCli(QStringList arguments) {
    arguments << QStringLiteral("--plugin-dir") << QStringLiteral(KW_PLUGIN_DIR);
    QProcess p;
    p.start(QStringLiteral(KW_BIN_DIR) + QStringLiteral("/koopman-cli"), arguments);
    if (!p.waitForFinished(240000))
        p.kill();
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
            QString::fromUtf8(p.readAllStandardOutput()), QString::fromUtf8(p.readAllStandardError())};
}

nlohmann::json parse(const QString& text) { return nlohmann::json::parse(text.toStdString()); }

} // namespace

class FitPredictCliTest : public QObject {
    Q_OBJECT

    bool pluginsBuilt() const {
        kw::PluginRegistry reg({QStringLiteral(KW_PLUGIN_DIR)});
        reg.load();
        return reg.basis("monomial") && reg.model("linear") && reg.basis("gaussian") &&
               reg.model("nonlinear");
    }

private slots:
    void initTestCase() {
        if (!QFile::exists(QStringLiteral(KW_BIN_DIR) + QStringLiteral("/koopman-cli")))
            QSKIP("koopman-cli is not built");
        if (!pluginsBuilt())
            QSKIP("the monomial/gaussian and linear/nonlinear plugins are not built");
    }

    void fitJsonMatchesRunFit() {
        const CliResult r = runCli({QStringLiteral("fit"), sessionDir(), QStringLiteral("--model"),
                                    QStringLiteral("linear"), QStringLiteral("--basis"),
                                    QStringLiteral("monomial"), QStringLiteral("--degree"),
                                    QStringLiteral("2"), QStringLiteral("--horizon"),
                                    QStringLiteral("3"), QStringLiteral("--json")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const nlohmann::json cli = parse(r.out);

        kw::PluginRegistry reg({QStringLiteral(KW_PLUGIN_DIR)});
        reg.load();
        koopman::FitRequest request;
        request.config.model = "linear";
        request.config.basis = "monomial";
        request.config.basisParams = {{"degree", 2}};
        request.horizon = 3;
        const nlohmann::json direct =
            koopman::runFit(koopman::loadSession(sessionDir().toStdString()), request, reg.lookup())
                .toJson();
        for (const char* key : {"basis", "model", "degree", "delays", "basis_dim", "lifted_dim",
                                "regressor_dim", "status", "rollout", "ridge", "train", "test"})
            QVERIFY2(cli[key] == direct[key],
                     qPrintable(QStringLiteral("%1: cli %2, runFit %3")
                                    .arg(QString::fromLatin1(key),
                                         QString::fromStdString(cli[key].dump()),
                                         QString::fromStdString(direct[key].dump()))));
        QCOMPARE(cli["train"]["h_step"]["horizon"].get<int>(), 3);
        QVERIFY(cli["fit_seconds"].is_number());
        QVERIFY(cli["estimate"]["bytes"].get<double>() > 0.0);
    }

    void badArgumentsGiveOneLineNamingThem_data() {
        QTest::addColumn<QStringList>("arguments");
        QTest::addColumn<QString>("named");
        const QString s = sessionDir();
        const QStringList base{QStringLiteral("fit"), s, QStringLiteral("--model"),
                               QStringLiteral("linear"), QStringLiteral("--basis"),
                               QStringLiteral("monomial")};
        QTest::newRow("unknown model")
            << QStringList{QStringLiteral("fit"), s, QStringLiteral("--model"), QStringLiteral("xyz")}
            << QStringLiteral("--model: unknown model 'xyz'");
        QTest::newRow("missing model") << QStringList{QStringLiteral("fit"), s}
                                       << QStringLiteral("--model");
        QTest::newRow("missing degree") << base << QStringLiteral("--degree");
        QTest::newRow("missing basis")
            << QStringList{QStringLiteral("fit"), s, QStringLiteral("--model"),
                           QStringLiteral("linear"), QStringLiteral("--degree"), QStringLiteral("2")}
            << QStringLiteral("--basis");
        QTest::newRow("unknown basis")
            << QStringList{QStringLiteral("fit"), s, QStringLiteral("--model"),
                           QStringLiteral("linear"), QStringLiteral("--basis"),
                           QStringLiteral("wavelet"), QStringLiteral("--degree"), QStringLiteral("2")}
            << QStringLiteral("--basis: unknown basis 'wavelet'");
        QTest::newRow("negative delays")
            << (base + QStringList{QStringLiteral("--degree"), QStringLiteral("2"),
                                   QStringLiteral("--delays"), QStringLiteral("-1")})
            << QStringLiteral("--delays");
        QTest::newRow("bad rollout")
            << (base + QStringList{QStringLiteral("--degree"), QStringLiteral("2"),
                                   QStringLiteral("--rollout"), QStringLiteral("sideways")})
            << QStringLiteral("--rollout");
        QTest::newRow("negative ridge")
            << (base + QStringList{QStringLiteral("--degree"), QStringLiteral("2"),
                                   QStringLiteral("--ridge"), QStringLiteral("-0.5")})
            << QStringLiteral("--ridge: expected a number >= 0");
        QTest::newRow("zero sigma")
            << QStringList{QStringLiteral("fit"), s, QStringLiteral("--model"),
                           QStringLiteral("linear"), QStringLiteral("--basis"),
                           QStringLiteral("gaussian"), QStringLiteral("--degree"),
                           QStringLiteral("2"), QStringLiteral("--sigma"), QStringLiteral("0")}
            << QStringLiteral("--sigma: expected a number > 0");
        QTest::newRow("bad degree")
            << (base + QStringList{QStringLiteral("--degree"), QStringLiteral("two")})
            << QStringLiteral("--degree");
        QTest::newRow("bad max-memory")
            << (base + QStringList{QStringLiteral("--degree"), QStringLiteral("2"),
                                   QStringLiteral("--max-memory"), QStringLiteral("lots")})
            << QStringLiteral("--max-memory");
        QTest::newRow("nonexistent session")
            << QStringList{QStringLiteral("fit"), QStringLiteral("/nonexistent/session"),
                           QStringLiteral("--model"), QStringLiteral("linear"),
                           QStringLiteral("--basis"), QStringLiteral("monomial"),
                           QStringLiteral("--degree"), QStringLiteral("2")}
            << QStringLiteral("/nonexistent/session");
        QTest::newRow("unknown option")
            << (base + QStringList{QStringLiteral("--degree"), QStringLiteral("2"),
                                   QStringLiteral("--colour")})
            << QStringLiteral("colour");
        QTest::newRow("predict missing model file")
            << QStringList{QStringLiteral("predict"), QStringLiteral("/nonexistent/MODEL.json"), s}
            << QStringLiteral("/nonexistent/MODEL.json");
    }
    void badArgumentsGiveOneLineNamingThem() {
        QFETCH(QStringList, arguments);
        QFETCH(QString, named);
        const CliResult r = runCli(arguments);
        QVERIFY2(r.exitCode != 0, qPrintable(r.out));
        const QString line = r.err.trimmed();
        QVERIFY2(!line.isEmpty() && !line.contains(QLatin1Char('\n')), qPrintable(r.err));
        QVERIFY2(line.contains(named), qPrintable(line));
        QVERIFY(r.out.isEmpty());
    }

    void refusedFitExitsNonZeroWithTheReason() {
        const CliResult r = runCli({QStringLiteral("fit"), sessionDir(), QStringLiteral("--model"),
                                    QStringLiteral("linear"), QStringLiteral("--basis"),
                                    QStringLiteral("monomial"), QStringLiteral("--degree"),
                                    QStringLiteral("2"), QStringLiteral("--max-memory"),
                                    QStringLiteral("1K"), QStringLiteral("--json")});
        QCOMPARE(r.exitCode, 1);
        const nlohmann::json j = parse(r.out);
        QCOMPARE(j["status"].get<std::string>(), std::string("refused"));
        QVERIFY(j["test"]["nrmse"].is_null());
        QVERIFY2(r.err.contains(QStringLiteral("1.00 KiB")), qPrintable(r.err));
    }

    void saveThenPredictReproducesTheTestNrmse() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const QString model = tmp.filePath(QStringLiteral("MODEL.json"));
        const QString traces = tmp.filePath(QStringLiteral("traces.csv"));
        const CliResult fit = runCli({QStringLiteral("fit"), sessionDir(), QStringLiteral("--model"),
                                      QStringLiteral("nonlinear"), QStringLiteral("--basis"),
                                      QStringLiteral("gaussian"), QStringLiteral("--degree"),
                                      QStringLiteral("4"), QStringLiteral("--seed"),
                                      QStringLiteral("7"), QStringLiteral("--sigma"),
                                      QStringLiteral("0.7"), QStringLiteral("--save"), model,
                                      QStringLiteral("--json")});
        QVERIFY2(fit.exitCode == 0, qPrintable(fit.err));
        const nlohmann::json fitted = parse(fit.out);
        QVERIFY(QFile::exists(model));

        const CliResult predict = runCli({QStringLiteral("predict"), model, sessionDir(),
                                          QStringLiteral("--out"), traces, QStringLiteral("--json")});
        QVERIFY2(predict.exitCode == 0, qPrintable(predict.err));
        const nlohmann::json predicted = parse(predict.out);
        QVERIFY(kwtest::near(predicted["test"]["nrmse"].get<double>(),
                             fitted["test"]["nrmse"].get<double>(), 1e-12));
        QVERIFY(kwtest::near(predicted["train"]["nrmse"].get<double>(),
                             fitted["train"]["nrmse"].get<double>(), 1e-12));
        QCOMPARE(predicted["test"]["samples"], fitted["test"]["samples"]);
        QCOMPARE(predicted["parts"].size(), std::size_t(4)); // train, test of run-1; run-2 ×2

        QFile csv(traces);
        QVERIFY(csv.open(QIODevice::ReadOnly | QIODevice::Text));
        const QStringList lines = QString::fromUtf8(csv.readAll()).split(QLatin1Char('\n'),
                                                                          Qt::SkipEmptyParts);
        QCOMPARE(lines.first(), QStringLiteral("t,run,part,role,y,y_predicted"));
        QCOMPARE(lines.size(), 1 + 1400 + 600); // every row of every part
        // Row 0 of a part is before the first prediction (d = 1): the predicted cell is empty.
        QVERIFY2(lines.at(1).endsWith(QLatin1Char(',')), qPrintable(lines.at(1)));
        QVERIFY2(!lines.at(3).endsWith(QLatin1Char(',')), qPrintable(lines.at(3)));

        const CliResult one = runCli({QStringLiteral("predict"), model, sessionDir(),
                                      QStringLiteral("--run"), QStringLiteral("run-2"),
                                      QStringLiteral("--json")});
        QVERIFY2(one.exitCode == 0, qPrintable(one.err));
        const nlohmann::json only = parse(one.out);
        QCOMPARE(only["parts"].size(), std::size_t(2));
        QCOMPARE(only["test"]["per_run"][0]["name"].get<std::string>(), std::string("run-2"));

        const CliResult human = runCli({QStringLiteral("predict"), model, sessionDir()});
        QVERIFY2(human.exitCode == 0, qPrintable(human.err));
        QVERIFY(human.out.contains(QStringLiteral("run-2")));

        const CliResult unknown = runCli({QStringLiteral("predict"), model, sessionDir(),
                                          QStringLiteral("--run"), QStringLiteral("run-9")});
        QVERIFY(unknown.exitCode != 0);
        QVERIFY2(unknown.err.trimmed().contains(QStringLiteral("--run: no run 'run-9'")),
                 qPrintable(unknown.err));
    }

    void modelsSavedByAnEarlierBuildPredictTheSame_data() {
        QTest::addColumn<QString>("name");
        for (const char* name : {"klm-monomial", "klm-gaussian", "knm-gaussian", "ssm-order3"})
            QTest::newRow(name) << QString::fromLatin1(name);
    }
    void modelsSavedByAnEarlierBuildPredictTheSame() {
        QFETCH(QString, name);
        const std::filesystem::path dir = kwtest::dataDir() / "legacy-models";
        const QString model =
            QString::fromStdString((dir / (name.toStdString() + ".MODEL.json")).string());
        std::ifstream in(dir / (name.toStdString() + ".predict.json"));
        const nlohmann::json expected = nlohmann::json::parse(in);
        const CliResult r =
            runCli({QStringLiteral("predict"), model, sessionDir(), QStringLiteral("--json")});
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const nlohmann::json predicted = parse(r.out);
        // Identical numbers, not merely close: the same model, the same arithmetic.
        for (const char* role : {"train", "test"})
            QVERIFY2(
                predicted[role] == expected[role],
                (std::string(role) + ": " + predicted[role].dump() + " vs " + expected[role].dump())
                    .c_str());
    }
};

QTEST_GUILESS_MAIN(FitPredictCliTest)
#include "FitPredictCliTest.moc"
