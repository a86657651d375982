// The plugin SDK end to end: the built tree installed into a temporary prefix
// (`cmake --install`, both components), examples/legendre-basis configured and built out of
// tree against that prefix only (find_package(KoopmanWorkbench)), and the installed CLI
// loading it from KOOPMAN_PLUGIN_PATH: it lists "legendre" and fits with --basis legendre
// on the installed demo session, with the closed-form sizes and, since Legendre products of
// total degree <= rho span the same polynomials as the monomials, the monomial fit's NRMSE.
#include "PackageSupport.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using kwpackage::Run;

class SdkPluginTest : public QObject {
    Q_OBJECT

    QTemporaryDir work_;
    QString prefix_;
    QString pluginBuild_;

    QString installed(const QString& relative) const {
        return prefix_ + QLatin1Char('/') + relative;
    }
    QString demoSession() const {
        return installed(QStringLiteral(KW_DATA_SUBDIR "/demo-session"));
    }
    Run cliWithLegendre(const QStringList& arguments) const {
        QProcessEnvironment env = kwpackage::installedEnvironment();
        env.insert(QStringLiteral("KOOPMAN_PLUGIN_PATH"), pluginBuild_);
        return kwpackage::run(installed(QStringLiteral("bin/koopman-cli")), arguments, env);
    }
    QJsonObject fit(const QString& basis, int degree) const {
        const Run run = cliWithLegendre(
            {QStringLiteral("fit"), demoSession(), QStringLiteral("--model"),
             QStringLiteral("linear"), QStringLiteral("--basis"), basis, QStringLiteral("--degree"),
             QString::number(degree), QStringLiteral("--json")});
        if (run.exitCode != 0)
            qWarning("%s", qPrintable(run.describe));
        return kwpackage::jsonObject(run.out);
    }

private slots:
    void initTestCase() {
        QVERIFY(work_.isValid());
        prefix_ = work_.filePath(QStringLiteral("prefix"));
        const Run install =
            kwpackage::run(QStringLiteral(KW_CMAKE_COMMAND),
                           {QStringLiteral("--install"), QStringLiteral(KW_BUILD_DIR),
                            QStringLiteral("--prefix"), prefix_});
        QVERIFY2(install.exitCode == 0, qPrintable(install.describe));
        QVERIFY(QFileInfo::exists(
            installed(QStringLiteral(KW_SDK_CMAKE_SUBDIR "/KoopmanWorkbenchConfig.cmake"))));
    }

    void legendreBuildsOutOfTreeAgainstTheInstalledSdk() {
        pluginBuild_ = work_.filePath(QStringLiteral("legendre-build"));
        QStringList configure{
            QStringLiteral("-S"), QStringLiteral(KW_SOURCE_DIR "/examples/legendre-basis"),
            QStringLiteral("-B"), pluginBuild_, QStringLiteral("-G"),
            QStringLiteral("Unix Makefiles"), QStringLiteral("-DCMAKE_PREFIX_PATH=") + prefix_,
            // Only the prefix: no package registry, no other installed SDK.
            QStringLiteral("-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF")};
        if (const QString ccache = kwpackage::tool(QStringLiteral("ccache")); !ccache.isEmpty())
            configure << QStringLiteral("-DCMAKE_CXX_COMPILER_LAUNCHER=") + ccache;
        const Run configured = kwpackage::run(QStringLiteral(KW_CMAKE_COMMAND), configure);
        QVERIFY2(configured.exitCode == 0, qPrintable(configured.describe));
        // The SDK it found is the one just installed.
        QFile cache(pluginBuild_ + QStringLiteral("/CMakeCache.txt"));
        QVERIFY(cache.open(QIODevice::ReadOnly));
        QVERIFY2(QString::fromUtf8(cache.readAll())
                     .contains(QStringLiteral("KoopmanWorkbench_DIR:PATH=") +
                               installed(QStringLiteral(KW_SDK_CMAKE_SUBDIR))),
                 "KoopmanWorkbench_DIR is not the temporary prefix's");
        const Run built =
            kwpackage::run(QStringLiteral(KW_CMAKE_COMMAND),
                           {QStringLiteral("--build"), pluginBuild_, QStringLiteral("-j2")});
        QVERIFY2(built.exitCode == 0, qPrintable(built.describe));
        const QStringList plugins =
            QDir(pluginBuild_).entryList({QStringLiteral("*.so")}, QDir::Files);
        QCOMPARE(plugins.size(), 1);
    }

    void installedCliListsTheOutsidePlugin() {
        if (pluginBuild_.isEmpty())
            QSKIP("the plugin did not build");
        const Run plugins = cliWithLegendre({QStringLiteral("plugins"), QStringLiteral("--json")});
        QVERIFY2(plugins.exitCode == 0, qPrintable(plugins.describe));
        const QJsonObject doc = kwpackage::jsonObject(plugins.out);
        QVERIFY2(doc.value(QStringLiteral("skipped")).toArray().isEmpty(), qPrintable(plugins.out));
        QJsonObject legendre;
        int bases = 0;
        for (const auto& b : doc.value(QStringLiteral("bases")).toArray()) {
            ++bases;
            if (b.toObject().value(QStringLiteral("id")).toString() == QLatin1String("legendre"))
                legendre = b.toObject();
        }
        QCOMPARE(bases, 6); // the five built-ins and the outside one
        QVERIFY2(!legendre.isEmpty(), qPrintable(plugins.out));
        QCOMPARE(legendre.value(QStringLiteral("kind")).toString(), QStringLiteral("basis"));
        QCOMPARE(legendre.value(QStringLiteral("apiVersion")).toInt(), KW_PLUGIN_API_VERSION);
        QVERIFY(legendre.value(QStringLiteral("path")).toString().startsWith(pluginBuild_));
        // Its schema makes --degree an option of fit, as for a built-in.
        const Run help = cliWithLegendre({QStringLiteral("fit"), QStringLiteral("--help")});
        QVERIFY2(help.out.contains(QStringLiteral("legendre")), qPrintable(help.out));
    }

    void installedCliFitsWithTheOutsideBasis() {
        if (pluginBuild_.isEmpty())
            QSKIP("the plugin did not build");
        // q = n(d+1) + m·d basis variables for the linear model (METHOD.md §3), from the
        // installed session's channels and the fit's delays.
        QFile sessionFile(demoSession() + QStringLiteral("/session.json"));
        QVERIFY(sessionFile.open(QIODevice::ReadOnly));
        const QJsonObject session = kwpackage::jsonObject(QString::fromUtf8(sessionFile.readAll()));
        const int n = int(session.value(QStringLiteral("outputs")).toArray().size());
        const int m = int(session.value(QStringLiteral("inputs")).toArray().size());
        QVERIFY(n > 0 && m > 0);
        for (int degree : {1, 2, 3}) {
            const QJsonObject legendre = fit(QStringLiteral("legendre"), degree);
            QCOMPARE(legendre.value(QStringLiteral("status")).toString(), QStringLiteral("ok"));
            QCOMPARE(legendre.value(QStringLiteral("basis")).toString(),
                     QStringLiteral("legendre"));
            const int d = legendre.value(QStringLiteral("delays")).toInt(-1);
            QVERIFY(d >= 0);
            const int q = n * (d + 1) + m * d;
            // N_h = C(q+ρ, ρ) − 1 (ψ adds the constant: N = C(q+ρ, ρ); the degree-one terms
            // are the variables themselves, METHOD.md §5).
            QCOMPARE(legendre.value(QStringLiteral("basis_dim")).toInteger(),
                     kwpackage::binomial(q + degree, degree) - 1);
            QCOMPARE(legendre.value(QStringLiteral("lifted_dim")).toInteger(),
                     kwpackage::binomial(q + degree, degree));
            const double train = legendre.value(QStringLiteral("train"))
                                     .toObject()
                                     .value(QStringLiteral("nrmse"))
                                     .toDouble(-1);
            const double test = legendre.value(QStringLiteral("test"))
                                    .toObject()
                                    .value(QStringLiteral("nrmse"))
                                    .toDouble(-1);
            QVERIFY(std::isfinite(train) && train > 0 && std::isfinite(test) && test > 0);
            // The lifted states of the two bases are one invertible linear map apart, so the
            // least-squares Koopman model and its free run are the same up to rounding (1e-10
            // relative measured at ρ ≤ 2). From ρ = 3 on the two Gram matrices are conditioned
            // differently and the minimum-norm solve truncates differently (2e-7 at ρ = 3, 1 %
            // at ρ = 4): only the sizes are compared there.
            if (degree > 2)
                continue;
            const QJsonObject monomial = fit(QStringLiteral("monomial"), degree);
            const double monomialTrain = monomial.value(QStringLiteral("train"))
                                             .toObject()
                                             .value(QStringLiteral("nrmse"))
                                             .toDouble(-1);
            const double monomialTest = monomial.value(QStringLiteral("test"))
                                            .toObject()
                                            .value(QStringLiteral("nrmse"))
                                            .toDouble(-1);
            QVERIFY2(std::abs(train - monomialTrain) <= 1e-6 * monomialTrain,
                     qPrintable(QStringLiteral("degree %1: train %2 against %3")
                                    .arg(degree)
                                    .arg(train, 0, 'g', 17)
                                    .arg(monomialTrain, 0, 'g', 17)));
            QVERIFY2(std::abs(test - monomialTest) <= 1e-6 * monomialTest,
                     qPrintable(QStringLiteral("degree %1: test %2 against %3")
                                    .arg(degree)
                                    .arg(test, 0, 'g', 17)
                                    .arg(monomialTest, 0, 'g', 17)));
        }
    }
};

QTEST_GUILESS_MAIN(SdkPluginTest)
#include "SdkPluginTest.moc"
