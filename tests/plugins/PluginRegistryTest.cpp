// The plugin host: search order, vetting before instantiation, and the reasons it records.
#include "registry/PluginRegistry.h"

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
};

QTEST_GUILESS_MAIN(PluginRegistryTest)
#include "PluginRegistryTest.moc"
