// The linear, bilinear and nonlinear plugins as the application sees them: found by the
// registry with their metadata, sized without building, fitted, saved and loaded back.
#include "ModelTestSystems.h"
#include "TestSupport.h"
#include "koopman/Error.h"
#include "registry/PluginRegistry.h"

#include <QObject>
#include <QtTest>

#include <algorithm>

using namespace koopman;

class ModelPluginsTest : public QObject {
    Q_OBJECT
private slots:
    void initTestCase() {
        registry_ = std::make_unique<kw::PluginRegistry>(QStringList{QStringLiteral(KW_PLUGIN_DIR)});
        registry_->load();
        for (const char* id : {"linear", "bilinear", "nonlinear"})
            if (!registry_->model(id))
                QSKIP("the model plugins are not built");
        if (!registry_->basis("monomial") || !registry_->basis("gaussian"))
            QSKIP("the basis plugins are not built");
    }

    void metadataDescribesTheParameters_data() {
        QTest::addColumn<QString>("id");
        QTest::addColumn<bool>("hasRollout");
        QTest::newRow("linear") << "linear" << true;
        QTest::newRow("bilinear") << "bilinear" << true;
        QTest::newRow("nonlinear") << "nonlinear" << false;
    }
    void metadataDescribesTheParameters() {
        QFETCH(QString, id);
        QFETCH(bool, hasRollout);
        const kw::PluginEntry* entry = registry_->entry("model", id.toStdString());
        QVERIFY(entry);
        const PluginMetadata* m = &entry->metadata;
        QCOMPARE(m->kind, std::string("model"));
        QCOMPARE(m->apiVersion, kPluginApiVersion);
        const auto find = [&](const std::string& name) {
            return std::find_if(m->parameters.begin(), m->parameters.end(),
                                [&](const ParameterSpec& p) { return p.id == name; });
        };
        QVERIFY(find("delays") != m->parameters.end());
        QCOMPARE(find("delays")->defaultValue.get<int>(), 1);
        QCOMPARE(*find("ridge")->min, 0.0);
        QCOMPARE(find("rollout") != m->parameters.end(), hasRollout);
        if (hasRollout)
            QCOMPARE(find("rollout")->choices, (std::vector<std::string>{"lifted", "relifted"}));
    }

    void sizesWithoutBuilding() {
        const ModelFactory* klm = registry_->model("linear");
        const BasisFactory* mono = registry_->basis("monomial");
        QVERIFY(klm->needsBasis());
        QCOMPARE(klm->basisVariables(1, 2, 1), 4);
        QCOMPARE(registry_->model("nonlinear")->basisVariables(1, 2, 1), 6);
        const ModelConfig c = kwmodels::config("linear", "monomial", 2, 1, 1, 2);
        const ModelDimensions d = klm->dimensions(c, mono);
        QCOMPARE(*d.basisDim, std::uint64_t(14));
        QCOMPARE(d.regressorDim, std::uint64_t(17));
        const ResourceEstimate e = klm->estimate(c, d, 998, 2000);
        QVERIFY(e.bytes > 0 && e.flops > 0 && !e.breakdown.empty());
        QVERIFY_THROWS_EXCEPTION(InputError, (void)klm->dimensions(c, nullptr));
    }

    void fitSaveLoadThroughPlugins_data() {
        QTest::addColumn<QString>("model");
        QTest::newRow("linear") << "linear";
        QTest::newRow("bilinear") << "bilinear";
        QTest::newRow("nonlinear") << "nonlinear";
    }
    void fitSaveLoadThroughPlugins() {
        QFETCH(QString, model);
        const ModelFactory* plugin = registry_->model(model.toStdString());
        const BasisFactory* gaussian = registry_->basis("gaussian");
        ModelConfig c = kwmodels::config(model.toStdString(), "gaussian", 5, 1, 1, 1);
        c.seed = 3;
        auto fitted = plugin->create(c, gaussian);
        QCOMPARE(fitted->id(), model.toStdString());
        fitted->fit({kwmodels::polynomialPart(300, 1)});
        const nlohmann::json saved = nlohmann::json::parse(fitted->toJson().dump());
        const auto back = plugin->load(saved, gaussian);
        const Part test = kwmodels::polynomialPart(100, 2);
        const Trajectory a = fitted->simulate(test);
        QVERIFY(!a.diverged);
        QVERIFY(back->simulate(test).y == a.y);
        QCOMPARE(back->dimensions().regressorDim, fitted->dimensions().regressorDim);
        QCOMPARE(back->dimensions().regressorDim, plugin->dimensions(c, gaussian).regressorDim);
        nlohmann::json broken = saved;
        broken.erase("basis");
        QVERIFY_THROWS_EXCEPTION(InputError, (void)plugin->load(broken, gaussian));
    }

private:
    std::unique_ptr<kw::PluginRegistry> registry_;
};

QTEST_GUILESS_MAIN(ModelPluginsTest)
#include "ModelPluginsTest.moc"
