// ModelConfig's one serialized form: every field survives toJson/fromJson, the layouts that
// earlier builds wrote (a top-level SSM "order", the seed among the basis parameters, the
// "parameters" object of a saved Koopman model) read into the same config, and a bad field
// is an error naming it.
#include "koopman/Error.h"
#include "koopman/models/ModelConfig.h"

#include <QtTest>

#include <nlohmann/json.hpp>

using koopman::ModelConfig;
using nlohmann::json;

namespace {

/// Every field away from its default.
ModelConfig everyFieldSet() {
    ModelConfig c;
    c.model = "bilinear";
    c.modelParams = {{"order", 3}, {"extra", "x"}};
    c.basis = "gaussian";
    c.basisParams = {{"degree", 7}, {"sigma", 0.35}};
    c.delays = 4;
    c.ridge = 1e-3;
    c.rollout = koopman::Rollout::Relifted;
    c.seed = 123456789012345ULL;
    return c;
}

} // namespace

class ModelConfigJsonTest : public QObject {
    Q_OBJECT

private slots:
    void everyFieldRoundTrips() {
        const ModelConfig c = everyFieldSet();
        const json j = c.toJson();
        QCOMPARE(j["degree"].get<int>(), 7); // CONTRACT.md names it beside basis_params
        QCOMPARE(j["seed"].get<std::uint64_t>(), c.seed);
        const ModelConfig back = ModelConfig::fromJson(json::parse(j.dump()));
        QVERIFY(back == c);
        QCOMPARE(back.toJson(), j);
        QVERIFY(ModelConfig::fromJson(ModelConfig().toJson()) == ModelConfig());
    }

    void aModelWithoutBasisHasNoBasisFields() {
        ModelConfig c;
        c.model = "ssm";
        c.modelParams = {{"order", 2}};
        const json j = c.toJson();
        QVERIFY(!j.contains("basis") && !j.contains("basis_params") && !j.contains("degree"));
        QVERIFY(ModelConfig::fromJson(j) == c);
    }

    void earlierLayoutsRead() {
        // The "config" of a MODEL.json written before modelParams existed.
        const json oldSsm = {
            {"model", "ssm"}, {"delays", 2}, {"ridge", 0.0}, {"rollout", "lifted"}, {"order", 3}};
        QCOMPARE(ModelConfig::fromJson(oldSsm).modelParams, json({{"order", 3}}));
        // The seed used to be a Gaussian parameter.
        const json oldGauss = {
            {"model", "nonlinear"}, {"basis", "gaussian"},
            {"delays", 1},          {"ridge", 0.0},
            {"rollout", "lifted"},  {"basis_params", {{"degree", 4}, {"seed", 7}, {"sigma", 0.7}}}};
        const ModelConfig g = ModelConfig::fromJson(oldGauss);
        QCOMPARE(g.seed, std::uint64_t(7));
        QCOMPARE(g.basisParams, json({{"degree", 4}, {"sigma", 0.7}}));
        // The "parameters" of a saved Koopman model: degree and seed at the top as well.
        const json params = {
            {"degree", 4},           {"delays", 1},
            {"ridge", 0.0},          {"seed", 7},
            {"rollout", "relifted"}, {"inputs", 2},
            {"outputs", 1},          {"basis_params", {{"degree", 4}, {"seed", 7}}}};
        const ModelConfig p = ModelConfig::fromJson(params);
        QCOMPARE(p.seed, std::uint64_t(7));
        QCOMPARE(p.degree(), 4);
        QCOMPARE(p.rollout, koopman::Rollout::Relifted);
        // A `fit` result of an ssm: basis and degree are null.
        const json fit = {{"model", "ssm"}, {"basis", nullptr}, {"degree", nullptr},
                          {"delays", 1},    {"ridge", 0.0},     {"rollout", "lifted"}};
        QVERIFY(ModelConfig::fromJson(fit).basis.empty());
    }

    void theBasisIsBuiltWithTheSeed() {
        ModelConfig c = everyFieldSet();
        const json args = c.basisArguments();
        QCOMPARE(args["seed"].get<std::uint64_t>(), c.seed);
        QCOMPARE(args["sigma"].get<double>(), 0.35);
        QVERIFY(!c.basisParams.contains("seed"));
    }

    void badFieldsAreNamed_data() {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("named");
        QTest::newRow("ridge") << R"({"ridge": -1})"
                               << "'ridge'";
        QTest::newRow("ridge text") << R"({"ridge": "a lot"})"
                                    << "'ridge'";
        QTest::newRow("delays") << R"({"delays": 1.5})"
                                << "'delays'";
        QTest::newRow("rollout") << R"({"rollout": "sideways"})"
                                 << "'rollout'";
        QTest::newRow("seed") << R"({"seed": -3})"
                              << "'seed'";
        QTest::newRow("basis_params") << R"({"basis_params": [1]})"
                                      << "'basis_params'";
        QTest::newRow("model_params") << R"({"model_params": 3})"
                                      << "'model_params'";
        QTest::newRow("degree disagrees")
            << R"({"basis": "monomial", "degree": 3, "basis_params": {"degree": 2}})"
            << "'degree'";
        QTest::newRow("not an object") << "[]"
                                       << "expected a JSON object";
    }
    void badFieldsAreNamed() {
        QFETCH(QString, text);
        QFETCH(QString, named);
        try {
            (void)ModelConfig::fromJson(json::parse(text.toStdString()), "workspace");
            QFAIL("no error");
        } catch (const koopman::InputError& e) {
            const QString message = QString::fromUtf8(e.what());
            QVERIFY2(message.startsWith(QStringLiteral("workspace: ")), qPrintable(message));
            QVERIFY2(message.contains(named), qPrintable(message));
        }
    }
};

QTEST_GUILESS_MAIN(ModelConfigJsonTest)
#include "ModelConfigJsonTest.moc"
