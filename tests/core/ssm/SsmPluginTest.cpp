// The ssm plugin as the applications see it: found by the registry in the build tree, its
// metadata, runFit on the conformance session (the pendulum, one split run and one test run
// with a gap), and MODEL.json written and read back to the same predictions.
#include "TestSupport.h"

#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/SavedModel.h"
#include "koopman/models/N4sid.h"
#include "koopman/models/StateSpaceModel.h"
#include "koopman/prep/Scaling.h"
#include "registry/PluginRegistry.h"

#include <QObject>
#include <QtTest>

#include <algorithm>

using namespace koopman;

class SsmPluginTest : public QObject {
    Q_OBJECT

    kw::PluginRegistry registry_{{QStringLiteral(KW_PLUGIN_DIR)}};

    Session pendulum() const {
        return loadSession(kwtest::dataDir() / "conformance" / "pendulum-session");
    }

    FitRequest request(int order) const {
        FitRequest r;
        r.config.model = "ssm";
        r.config.delays = 1;
        if (order > 0)
            r.config.modelParams["order"] = order;
        return r;
    }

private slots:
    void initTestCase() {
        registry_.load();
        if (!registry_.model("ssm"))
            QSKIP("the ssm plugin is not built");
    }

    void metadataDescribesTheOrder() {
        const kw::PluginEntry* entry = registry_.entry("model", "ssm");
        QVERIFY(entry);
        const PluginMetadata* meta = &entry->metadata;
        QCOMPARE(QString::fromStdString(meta->kind), QStringLiteral("model"));
        QCOMPARE(meta->apiVersion, kPluginApiVersion);
        QCOMPARE(QString::fromStdString(meta->parameters[0].id), QStringLiteral("order"));
        QCOMPARE(meta->parameters[0].defaultValue.get<int>(), 0);
        QCOMPARE(*meta->parameters[0].min, 0.0);
        const ModelFactory* plugin = registry_.model("ssm");
        QVERIFY(!plugin->needsBasis());
        QCOMPARE(plugin->basisVariables(2, 3, 1), 0);
        ModelConfig c = request(3).config;
        c.inputs = 2;
        c.outputs = 1;
        const ModelDimensions dims = plugin->dimensions(c, nullptr);
        QCOMPARE(*dims.order, 3);
        QCOMPARE(dims.regressorDim, std::uint64_t(5));
        QVERIFY(plugin->estimate(c, dims, 1000, 1000).bytes > 0.0);
    }

    void fitsTheConformanceSession() {
        const Session session = pendulum();
        const FitOutcome out = runFit(session, request(0), registry_.lookup());
        QVERIFY2(out.status == FitStatus::Ok, out.reason.c_str());
        QVERIFY(out.dims.order && *out.dims.order >= 1 && *out.dims.order <= 9);
        QCOMPARE(out.dims.regressorDim, std::uint64_t(*out.dims.order + 2));
        // Scored on the Koopman models' samples: rows d+1 … K−1 of every part.
        QCOMPARE(out.train.samples, Index(998));
        QCOMPARE(out.test.samples, Index(994));
        QVERIFY(out.train.nrmse && std::isfinite(*out.train.nrmse));
        QVERIFY(out.test.nrmse && std::isfinite(*out.test.nrmse));
        // A linear model of this pendulum is not exact, yet a sane baseline: well below the
        // NRMSE of predicting a constant (≈ 0.2 to 0.3 of the range for such a trace).
        QVERIFY2(*out.train.nrmse < 0.2, qPrintable(QString::number(*out.train.nrmse)));
        QVERIFY2(*out.test.nrmse < 0.2, qPrintable(QString::number(*out.test.nrmse)));
        const nlohmann::json j = out.toJson();
        QVERIFY(j["basis_dim"].is_null() && j["lifted_dim"].is_null());
        QCOMPARE(j["order"].get<int>(), *out.dims.order);
        // The subspace step in words: the s·n singular values, the order and how it was chosen.
        QCOMPARE(j["ssm"]["order"].get<int>(), *out.dims.order);
        QCOMPARE(j["ssm"]["order_rule"].get<std::string>(), std::string("sv-gap"));
        const auto sv = j["ssm"]["singular_values"].get<std::vector<double>>();
        QCOMPARE(sv.size(), std::size_t(10));
        QVERIFY(std::is_sorted(sv.rbegin(), sv.rend()));
        Vector values = Eigen::Map<const Vector>(sv.data(), Index(sv.size()));
        QCOMPARE(orderFromGap(values), *out.dims.order);
        const FitOutcome given = runFit(session, request(3), registry_.lookup());
        QCOMPARE(given.toJson()["ssm"]["order_rule"].get<std::string>(), std::string("user"));
        QCOMPARE(given.toJson()["ssm"]["order"].get<int>(), 3);
        qInfo("pendulum ssm: order %d, train NRMSE %.6f, test NRMSE %.6f", *out.dims.order,
              *out.train.nrmse, *out.test.nrmse);
    }

    void savedModelPredictsBitIdentically() {
        const Session session = pendulum();
        const FitOutcome out = runFit(session, request(4), registry_.lookup());
        QVERIFY2(out.status == FitStatus::Ok, out.reason.c_str());
        const nlohmann::json saved = nlohmann::json::parse(savedModelJson(out, session).dump());
        const SavedModel loaded = loadSavedModel(saved, registry_.lookup());
        QVERIFY(loaded.basisId.empty());
        for (const Part& part : partsOf(session, PartRole::Test)) {
            const Part scaled = out.scaling.scalePart(part);
            QVERIFY(loaded.model->simulate(scaled).y == out.model->simulate(scaled).y);
            QVERIFY(loaded.model->predictAhead(scaled, 2).y ==
                    out.model->predictAhead(scaled, 2).y);
        }
    }

    void orderBeyondTheShiftStructureFails() {
        // n = 1 output: at most (s − 1)·n = 9 states.
        const FitOutcome out = runFit(pendulum(), request(10), registry_.lookup());
        QVERIFY(out.status == FitStatus::Failed || out.status == FitStatus::Refused);
        QVERIFY2(out.reason.find("order 10") != std::string::npos, out.reason.c_str());
    }
};

QTEST_GUILESS_MAIN(SsmPluginTest)
#include "SsmPluginTest.moc"
