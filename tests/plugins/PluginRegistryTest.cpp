// The plugin host: search order, vetting before instantiation, and the reasons it records.
#include "registry/PluginRegistry.h"

#include "CliRunner.h"
#include "TestSupport.h"

#include <QtTest>

class PluginRegistryTest : public QObject {
    Q_OBJECT

private:
    static QString reasonFor(const kw::PluginRegistry& r, const QString& fileStem) {
        for (const auto& e : r.errors())
            if (e.path.contains(fileStem))
                return e.reason;
        return {};
    }

private slots:
    void goodPluginsLoadDespiteBrokenOnes() {
        kw::PluginRegistry registry({QStringLiteral(KW_TEST_PLUGIN_DIR)});
        registry.load();
        const koopman::BasisFactory* constant = registry.basis("test-constant");
        QVERIFY(constant);
        QCOMPARE(constant->basisDimension(3, {{"degree", 4}}), std::uint64_t(4));
        auto basis = constant->create(3, {{"degree", 2}, {"value", 0.25}});
        koopman::Matrix v = koopman::Matrix::Zero(5, 3);
        koopman::Matrix out(5, 2);
        basis->evaluate(v, out);
        QCOMPARE(out(4, 1), 0.25);
        const koopman::ModelFactory* echo = registry.model("test-echo");
        QVERIFY(echo);
        QVERIFY(!echo->needsBasis());
        const kw::PluginEntry* entry = registry.entry("basis", "test-constant");
        QVERIFY(entry);
        QCOMPARE(entry->metadata.name, std::string("Test constant basis"));
        QCOMPARE(entry->metadata.parameters.size(), std::size_t(2));
        QCOMPARE(entry->metadata.parameters[0].id, std::string("degree"));
        QCOMPARE(*entry->metadata.parameters[0].max, 5.0);
    }

    void brokenPluginsAreListedWithTheirReason() {
        kw::PluginRegistry registry({QStringLiteral(KW_TEST_PLUGIN_DIR)});
        registry.load();
        QVERIFY(reasonFor(registry, "kwtest_b_constant_basis_duplicate").contains("duplicate"));
        QVERIFY(reasonFor(registry, "kwtest_c_wrong_api").contains("API version 99"));
        QVERIFY(reasonFor(registry, "kwtest_c_api_one")
                    .contains("speaks API version 1, this build speaks 2"));
        QVERIFY(!registry.basis("test-api-one"));
        QVERIFY(reasonFor(registry, "kwtest_d_missing_symbol").contains("cannot load"));
        QVERIFY(reasonFor(registry, "kwtest_e_wrong_iid").contains("org.example.SomethingElse"));
        QVERIFY(reasonFor(registry, "kwtest_g_not_a_plugin").contains("not a Qt plugin"));
        QVERIFY(!registry.basis("test-future"));
        QVERIFY(!registry.basis("test-constant-2"));
        QVERIFY(!registry.basis("test-wrong-iid"));
    }

    void searchPathOrderAndNoWorkingDirectory() {
        qputenv("KOOPMAN_PLUGIN_PATH", "/nonexistent/env-a:/nonexistent/env-b");
        kw::PluginRegistry registry({QStringLiteral("/nonexistent/cli")});
        const QStringList path = registry.searchPath();
        qunsetenv("KOOPMAN_PLUGIN_PATH");
        QCOMPARE(path.value(0), QStringLiteral("/nonexistent/cli"));
        QCOMPARE(path.value(1), QStringLiteral("/nonexistent/env-a"));
        QCOMPARE(path.value(2), QStringLiteral("/nonexistent/env-b"));
        QCOMPARE(path.value(3), QStringLiteral(KW_PLUGIN_DIR));
        QVERIFY(path.value(4).endsWith(QStringLiteral("lib/koopman-workbench/plugins")));
        for (const QString& dir : path)
            QVERIFY2(!QDir::isRelativePath(dir), qPrintable(dir));
    }

    void relativeFolderIsRefused() {
        kw::PluginRegistry registry({QStringLiteral("relative/plugins")});
        registry.load();
        QVERIFY(reasonFor(registry, "relative/plugins").contains("working directory"));
    }

    void firstFolderWinsOnDuplicateIds() {
        // The tests' folder given twice under two spellings: every id is taken by the first.
        kw::PluginRegistry registry(
            {QStringLiteral(KW_TEST_PLUGIN_DIR), QStringLiteral(KW_TEST_PLUGIN_DIR "/.")});
        registry.load();
        const kw::PluginEntry* entry = registry.entry("basis", "test-constant");
        QVERIFY(entry);
        QVERIFY(entry->path.contains("kwtest_a_constant_basis"));
    }

    void builtInIsNeverReplacedAndTheShadowIsNamed() {
        // Before, a KOOPMAN_PLUGIN_PATH plugin with a built-in's id silently replaced it.
        kw::PluginRegistry probe;
        probe.load();
        const kw::PluginEntry* builtIn = probe.entry("basis", "monomial");
        if (!builtIn)
            QSKIP("the monomial plugin is not built");
        const QString shadowDir = QStringLiteral(KW_TEST_PLUGIN_DIR "/shadow");
        qputenv("KOOPMAN_PLUGIN_PATH", shadowDir.toUtf8());
        kw::PluginRegistry registry;
        registry.load();
        qunsetenv("KOOPMAN_PLUGIN_PATH");
        const kw::PluginEntry* monomial = registry.entry("basis", "monomial");
        QVERIFY(monomial);
        QCOMPARE(monomial->path, builtIn->path);
        QVERIFY(monomial->builtIn);
        QCOMPARE(registry.warnings().size(), 1);
        const QString w = registry.warnings().first();
        QVERIFY2(w.contains("kwtest_shadow_monomial") && w.contains(builtIn->path) &&
                     w.contains("'monomial'") && w.contains("built-in is used"),
                 qPrintable(w));
        QVERIFY(reasonFor(registry, "kwtest_shadow_monomial").contains("never replaced"));

        // The CLI prints the warning once on stderr and `plugins` lists the skipped file.
        if (!QFile::exists(QStringLiteral(KW_BIN_DIR "/koopman-cli")))
            return;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("KOOPMAN_PLUGIN_PATH"), shadowDir);
        const kwtest::CliRun r = kwtest::runKoopmanCli({"plugins"}, 60000, false, env);
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        QCOMPARE(r.errLines().size(), 1);
        QVERIFY2(r.err.startsWith("warning: plugin ") && r.err.contains("kwtest_shadow_monomial"),
                 qPrintable(r.err));
        QVERIFY2(r.out.contains("Skipped:") && r.out.contains("kwtest_shadow_monomial") &&
                     r.out.contains("never replaced"),
                 qPrintable(r.out));
    }
};

QTEST_GUILESS_MAIN(PluginRegistryTest)
#include "PluginRegistryTest.moc"
