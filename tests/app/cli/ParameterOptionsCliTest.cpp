// The options of `fit` and `sweep` come from the plugins' schemas: every parameter of every
// loaded plugin is an option that --help lists with its bounds and default, a value just
// beyond a bound of the metadata is refused naming the option and the bound, and a value on
// the bound is accepted.
#include "TestSupport.h"

#include "koopman/schema/PluginMetadata.h"
#include "registry/PluginRegistry.h"

#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QtTest>

namespace {

struct CliResult {
    int exitCode = -1;
    QString out;
    QString err;
};

QString sessionDir() {
    return QString::fromStdString(
        (kwtest::dataDir() / "conformance" / "pendulum-session").string());
}

CliResult runCli(QStringList arguments) {
    arguments << QStringLiteral("--plugin-dir") << QStringLiteral(KW_PLUGIN_DIR);
    QProcess p;
    p.start(QStringLiteral(KW_BIN_DIR) + QStringLiteral("/koopman-cli"), arguments);
    if (!p.waitForFinished(240000))
        p.kill();
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
            QString::fromUtf8(p.readAllStandardOutput()),
            QString::fromUtf8(p.readAllStandardError())};
}

/// Help text with its line wrapping undone, so that a phrase can be searched for.
QString unwrapped(const QString& text) {
    return QString(text).replace(QRegularExpression(QStringLiteral("\\s+")), QStringLiteral(" "));
}

QString q(const std::string& s) {
    return QString::fromStdString(s);
}

QString number(double v) {
    return QString::number(v, 'g', 15);
}

} // namespace

class ParameterOptionsCliTest : public QObject {
    Q_OBJECT

    kw::PluginRegistry registry_{{QStringLiteral(KW_PLUGIN_DIR)}};

    const koopman::ParameterSpec& spec(const char* kind, const char* plugin, const char* id) {
        const kw::PluginEntry* e = registry_.entry(kind, plugin);
        const koopman::ParameterSpec* s = e ? e->metadata.parameters.find(id) : nullptr;
        if (!s)
            qFatal("plugin %s has no parameter %s", plugin, id);
        return *s;
    }

private slots:
    void initTestCase() {
        if (!QFile::exists(QStringLiteral(KW_BIN_DIR) + QStringLiteral("/koopman-cli")))
            QSKIP("koopman-cli is not built");
        registry_.load();
        for (const char* m : {"linear", "ssm"})
            if (!registry_.model(m))
                QSKIP("the model plugins are not built");
        for (const char* b : {"monomial", "gaussian"})
            if (!registry_.basis(b))
                QSKIP("the basis plugins are not built");
    }

    void helpListsEveryParameterWithItsBounds() {
        for (const QString& command : {QStringLiteral("fit"), QStringLiteral("sweep")}) {
            const CliResult r = runCli({command, QStringLiteral("--help")});
            QCOMPARE(r.exitCode, 0);
            const QString help = unwrapped(r.out);
            int listed = 0;
            for (const char* kind : {"model", "basis"})
                for (const kw::PluginEntry* e : registry_.entries(kind))
                    for (const koopman::ParameterSpec& p : e->metadata.parameters) {
                        // The sweep has ranges of its own for the degree and the delays.
                        const bool range = p.id == "degree" || p.id == "delays";
                        if (command == QLatin1String("sweep") && range)
                            continue;
                        QVERIFY2(help.contains(QStringLiteral("--") + q(p.id)),
                                 qPrintable(command + QStringLiteral(": --") + q(p.id)));
                        QVERIFY2(help.contains(q(p.expectation())),
                                 qPrintable(command + QStringLiteral(": ") + q(e->metadata.id) +
                                            QStringLiteral(" ") + q(p.id) + QStringLiteral(": ") +
                                            q(p.expectation())));
                        ++listed;
                    }
            QVERIFY(listed >= 5);
        }
    }

    void fitBoundsAreTheMetadata_data() {
        QTest::addColumn<QStringList>("setup"); // model and basis options
        QTest::addColumn<QString>("kind");
        QTest::addColumn<QString>("plugin");
        QTest::addColumn<QString>("id");
        const QString s = sessionDir();
        // Accepted values must be cheap to fit or be refused by the guard (exit 1), which
        // still means the command line was accepted.
        QTest::newRow("delays of ssm")
            << QStringList{QStringLiteral("--model"), QStringLiteral("ssm")} << "model"
            << "ssm"
            << "delays";
        QTest::newRow("delays of linear")
            << QStringList{QStringLiteral("--model"),      QStringLiteral("linear"),
                           QStringLiteral("--basis"),      QStringLiteral("monomial"),
                           QStringLiteral("--degree"),     QStringLiteral("1"),
                           QStringLiteral("--max-memory"), QStringLiteral("1K")}
            << "model"
            << "linear"
            << "delays";
        QTest::newRow("order of ssm")
            << QStringList{QStringLiteral("--model"), QStringLiteral("ssm"),
                           QStringLiteral("--max-memory"), QStringLiteral("1K")}
            << "model"
            << "ssm"
            << "order";
        QTest::newRow("degree of monomial")
            << QStringList{QStringLiteral("--model"),      QStringLiteral("linear"),
                           QStringLiteral("--basis"),      QStringLiteral("monomial"),
                           QStringLiteral("--max-memory"), QStringLiteral("1K")}
            << "basis"
            << "monomial"
            << "degree";
        QTest::newRow("degree of gaussian")
            << QStringList{QStringLiteral("--model"),      QStringLiteral("linear"),
                           QStringLiteral("--basis"),      QStringLiteral("gaussian"),
                           QStringLiteral("--max-memory"), QStringLiteral("1K")}
            << "basis"
            << "gaussian"
            << "degree";
    }
    void fitBoundsAreTheMetadata() {
        QFETCH(QStringList, setup);
        QFETCH(QString, kind);
        QFETCH(QString, plugin);
        QFETCH(QString, id);
        const koopman::ParameterSpec& p =
            spec(qPrintable(kind), qPrintable(plugin), qPrintable(id));
        QVERIFY(p.max && !p.maxExclusive);
        const QStringList base = QStringList{QStringLiteral("fit"), sessionDir()} + setup;
        const QString option = QStringLiteral("--") + id;

        const CliResult beyond = runCli(base + QStringList{option, number(*p.max + 1)});
        QCOMPARE(beyond.exitCode, 2);
        const QString line = beyond.err.trimmed();
        QVERIFY2(line.startsWith(QStringLiteral("koopman-cli fit: ") + option + QLatin1Char(':')),
                 qPrintable(line));
        QVERIFY2(line.contains(q(p.expectation())), qPrintable(line));
        QVERIFY2(line.contains(number(*p.max)), qPrintable(line));

        const CliResult onBound = runCli(base + QStringList{option, number(*p.max)});
        QVERIFY2(onBound.exitCode == 0 || onBound.exitCode == 1, qPrintable(onBound.err));
        QVERIFY2(!onBound.err.contains(option + QLatin1Char(':')), qPrintable(onBound.err));
    }

    void exclusiveBoundIsRefusedOnTheBound() {
        const koopman::ParameterSpec& sigma = spec("basis", "gaussian", "sigma");
        QVERIFY(sigma.min && sigma.minExclusive);
        const CliResult r =
            runCli({QStringLiteral("fit"), sessionDir(), QStringLiteral("--model"),
                    QStringLiteral("linear"), QStringLiteral("--basis"), QStringLiteral("gaussian"),
                    QStringLiteral("--degree"), QStringLiteral("2"), QStringLiteral("--sigma"),
                    number(*sigma.min)});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(QStringLiteral("--sigma: ") +
                                q(sigma.expectation()).prepend(QStringLiteral("expected "))),
                 qPrintable(r.err));
    }

    void sweepRangesAreBoundedByEverySweptPlugin() {
        const koopman::ParameterSpec& degree = spec("basis", "monomial", "degree");
        const CliResult r =
            runCli({QStringLiteral("sweep"), sessionDir(), QStringLiteral("--bases"),
                    QStringLiteral("gaussian,monomial"), QStringLiteral("--models"),
                    QStringLiteral("linear"), QStringLiteral("--degrees"),
                    QStringLiteral("1-") + number(*degree.max + 1), QStringLiteral("--quiet")});
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(QStringLiteral("--degrees: basis 'monomial'")), qPrintable(r.err));
        QVERIFY2(r.err.contains(q(degree.expectation())), qPrintable(r.err));

        const koopman::ParameterSpec& delays = spec("model", "linear", "delays");
        const CliResult d = runCli(
            {QStringLiteral("sweep"), sessionDir(), QStringLiteral("--bases"),
             QStringLiteral("monomial"), QStringLiteral("--models"), QStringLiteral("linear"),
             QStringLiteral("--degrees"), QStringLiteral("1"), QStringLiteral("--delays"),
             number(*delays.max + 1), QStringLiteral("--quiet")});
        QCOMPARE(d.exitCode, 2);
        QVERIFY2(d.err.contains(QStringLiteral("--delays: model 'linear'")), qPrintable(d.err));
    }

    void anOptionThePluginsDoNotReadWarns() {
        const CliResult r = runCli({QStringLiteral("fit"), sessionDir(), QStringLiteral("--model"),
                                    QStringLiteral("ssm"), QStringLiteral("--degree"),
                                    QStringLiteral("3"), QStringLiteral("--json")});
        QCOMPARE(r.exitCode, 0);
        QVERIFY2(r.err.contains(QStringLiteral("warning: --degree is ignored by model 'ssm'")),
                 qPrintable(r.err));
        const CliResult order =
            runCli({QStringLiteral("fit"), sessionDir(), QStringLiteral("--model"),
                    QStringLiteral("linear"), QStringLiteral("--basis"), QStringLiteral("monomial"),
                    QStringLiteral("--degree"), QStringLiteral("1"), QStringLiteral("--order"),
                    QStringLiteral("3"), QStringLiteral("--json")});
        QCOMPARE(order.exitCode, 0);
        QVERIFY2(order.err.contains(QStringLiteral("warning: --order is ignored")),
                 qPrintable(order.err));
    }
};

QTEST_GUILESS_MAIN(ParameterOptionsCliTest)
#include "ParameterOptionsCliTest.moc"
