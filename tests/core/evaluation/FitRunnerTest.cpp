// runFit around the models: the guard (refusal with numbers, a memory limit, a shared budget),
// failures reported as a status, the validation hold-out of Algorithm 1, unknown plugin ids,
// the `fit` JSON object, and MODEL.json saved and loaded back.
#include "PluginFixture.h"
#include "ScriptedModel.h"
#include "TestSupport.h"

#include "koopman/Error.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/MemoryBudget.h"
#include "koopman/evaluation/SavedModel.h"

#include <QtTest>

using koopman::FitStatus;
using koopman::Index;
using koopman::Part;

namespace {

/// A model plugin of the test's own: no basis, a fixed estimate, and a model that predicts
/// the measured outputs plus 0.1, or throws from fit() when asked to.
class ScriptedModelFactory : public koopman::ModelFactory {
public:
    double bytes = 1000.0;
    bool throwOnFit = false;
    mutable int fits = 0;

    bool needsBasis() const override { return false; }
    int basisVariables(int, int, int) const override { return 0; }
    koopman::ModelDimensions dimensions(const koopman::ModelConfig&,
                                        const koopman::BasisFactory*) const override {
        koopman::ModelDimensions d;
        d.regressorDim = 3;
        return d;
    }
    koopman::ResourceEstimate estimate(const koopman::ModelConfig&, const koopman::ModelDimensions&,
                                       std::uint64_t, std::uint64_t) const override {
        return {bytes, 5e9, "scripted matrices"};
    }
    std::unique_ptr<koopman::Model> create(const koopman::ModelConfig& config,
                                           const koopman::BasisFactory*) const override {
        struct Fitting : kwtest::ScriptedModel {
            const ScriptedModelFactory* owner;
            Fitting(const ScriptedModelFactory* o, int d)
                : ScriptedModel(d, [](const Part&, Index, Index) { return 0.1; }), owner(o) {}
            void fit(const std::vector<Part>&, koopman::CancelFlag) override {
                ++owner->fits;
                if (owner->throwOnFit)
                    throw koopman::NumericalError("the scripted fit is singular");
            }
        };
        return std::make_unique<Fitting>(this, config.delays);
    }
    std::unique_ptr<koopman::Model> load(const nlohmann::json&,
                                         const koopman::BasisFactory*) const override {
        return nullptr;
    }
};

koopman::PluginLookup lookupOf(const ScriptedModelFactory& plugin) {
    koopman::PluginLookup l;
    l.basis = [](const std::string&) { return nullptr; };
    l.model = [&plugin](const std::string& id) -> const koopman::ModelFactory* {
        return id == "scripted" ? &plugin : nullptr;
    };
    l.ids = [](const std::string& kind) {
        return kind == "model" ? std::vector<std::string>{"scripted"} : std::vector<std::string>{};
    };
    return l;
}

koopman::FitRequest scriptedRequest() {
    koopman::FitRequest r;
    r.config.model = "scripted";
    r.config.delays = 1;
    return r;
}

koopman::FitRequest request(const std::string& basis, const std::string& model, int degree,
                            int delays = 1) {
    koopman::FitRequest r;
    r.config.basis = basis;
    r.config.model = model;
    r.config.delays = delays;
    r.config.basisParams = {{"degree", degree}};
    return r;
}

QString messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return QString::fromUtf8(e.what());
    }
    return {};
}

} // namespace

class FitRunnerTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kwtest::PluginFixture> plugins_;
    koopman::Session session_;

    void requirePlugins(const std::string& basis, const std::string& model) {
        if (!plugins_->has(basis, model))
            QSKIP("the basis/model plugins are not built");
    }

private slots:
    void initTestCase() {
        plugins_ = std::make_unique<kwtest::PluginFixture>();
        session_ = kwtest::conformanceSession();
    }

    void scoresTrainAndTestWithTheScriptedModel() {
        ScriptedModelFactory plugin;
        const auto outcome = koopman::runFit(session_, scriptedRequest(), lookupOf(plugin));
        QCOMPARE(outcome.status, FitStatus::Ok);
        QCOMPARE(plugin.fits, 1);
        QCOMPARE(outcome.train.samples, Index(998)); // run-1 rows [0, 1000): k = 2 … 999
        QCOMPARE(outcome.test.samples, Index(994));  // 398 + two gap parts of 298
        QCOMPARE(outcome.config.inputs, 2);
        QCOMPARE(outcome.config.outputs, 1);
        const auto j = outcome.toJson();
        QVERIFY(j["basis"].is_null());
        QVERIFY(j["basis_dim"].is_null());
        QCOMPARE(j["regressor_dim"].get<int>(), 3);
        QCOMPARE(j["status"].get<std::string>(), std::string("ok"));
        KW_EXPECT_NEAR(j["estimate"]["seconds"].get<double>(), 5e9 / koopman::kNominalFlopsPerSecond, 1e-12);
        for (const char* key : {"model", "degree", "delays", "lifted_dim", "train", "test",
                                "fit_seconds", "rollout", "ridge", "estimate"})
            QVERIFY2(j.contains(key), key);
    }

    void aFitThatThrowsIsFailedWithItsReason() {
        ScriptedModelFactory plugin;
        plugin.throwOnFit = true;
        const auto outcome = koopman::runFit(session_, scriptedRequest(), lookupOf(plugin));
        QCOMPARE(outcome.status, FitStatus::Failed);
        QVERIFY(!outcome.model);
        QCOMPARE(outcome.reason, std::string("the scripted fit is singular"));
        const auto j = outcome.toJson();
        QCOMPARE(j["status"].get<std::string>(), std::string("failed"));
        QVERIFY(j["train"]["nrmse"].is_null());
        QCOMPARE(j["reason"].get<std::string>(), outcome.reason);
    }

    void maxMemoryRefusesWithTheNumbers() {
        ScriptedModelFactory plugin;
        plugin.bytes = 3.0 * 1024 * 1024;
        auto r = scriptedRequest();
        r.maxMemoryBytes = 1024.0 * 1024;
        const auto outcome = koopman::runFit(session_, r, lookupOf(plugin));
        QCOMPARE(outcome.status, FitStatus::Refused);
        QCOMPARE(plugin.fits, 0);
        const QString reason = QString::fromStdString(outcome.reason);
        QVERIFY2(reason.contains(QStringLiteral("3.00 MiB")), qPrintable(reason));
        QVERIFY2(reason.contains(QStringLiteral("1.00 MiB")), qPrintable(reason));
        QVERIFY2(reason.contains(QStringLiteral("scripted matrices")), qPrintable(reason));
        QVERIFY(outcome.toJson()["test"]["nrmse"].is_null());
        QCOMPARE(outcome.toJson()["status"].get<std::string>(), std::string("refused"));
    }

    void aSharedBudgetIsHonouredAndReleased() {
        ScriptedModelFactory plugin;
        plugin.bytes = 600.0;
        koopman::MemoryBudget budget(1000.0, "shared");
        const auto ok = koopman::runFit(session_, scriptedRequest(), lookupOf(plugin), &budget);
        QCOMPARE(ok.status, FitStatus::Ok);
        QCOMPARE(budget.reserved(), 0.0); // given back after the fit
        plugin.bytes = 1001.0;
        const auto refused = koopman::runFit(session_, scriptedRequest(), lookupOf(plugin), &budget);
        QCOMPARE(refused.status, FitStatus::Refused);
        QVERIFY(QString::fromStdString(refused.reason).contains(QStringLiteral("shared")));
    }

    void validationHoldsOutTheLastFractionOfEveryTrainingPart() {
        ScriptedModelFactory plugin;
        auto r = scriptedRequest();
        r.validationFraction = 0.2;
        const auto outcome = koopman::runFit(session_, r, lookupOf(plugin));
        QCOMPARE(plugin.fits, 2); // the validation fit, and the fit on all training data
        QVERIFY(outcome.validation.has_value());
        // run-1's training part has 1000 rows: the last 200 are held out, scored k = 2 … 199.
        QCOMPARE(outcome.validation->samples, Index(198));
        QCOMPARE(outcome.train.samples, Index(998)); // the reported fit uses all of them
        QVERIFY(outcome.toJson().contains("validation"));
    }

    void rejectsBadRequestsNamingTheParameter() {
        ScriptedModelFactory plugin;
        auto r = scriptedRequest();
        r.config.delays = -1;
        QVERIFY(messageOf([&] {
                    (void)koopman::runFit(session_, r, lookupOf(plugin));
                }).startsWith(QStringLiteral("delays (d): ")));
        r = scriptedRequest();
        r.horizon = -2;
        QVERIFY(messageOf([&] {
                    (void)koopman::runFit(session_, r, lookupOf(plugin));
                }).startsWith(QStringLiteral("horizon: ")));
        r = scriptedRequest();
        r.config.model = "xyz";
        const QString unknown =
            messageOf([&] { (void)koopman::runFit(session_, r, lookupOf(plugin)); });
        QCOMPARE(unknown, QStringLiteral("unknown model 'xyz' (known: scripted)"));
    }

    void unknownBasisListsTheKnownOnes() {
        requirePlugins("monomial", "linear");
        const QString m = messageOf(
            [&] { (void)koopman::runFit(session_, request("xyz", "linear", 2), plugins_->lookup()); });
        QVERIFY2(m.startsWith(QStringLiteral("unknown basis 'xyz' (known: ")), qPrintable(m));
        QVERIFY2(m.contains(QStringLiteral("monomial")), qPrintable(m));
        const QString missing = messageOf(
            [&] { (void)koopman::runFit(session_, request("", "linear", 2), plugins_->lookup()); });
        QCOMPARE(missing, QStringLiteral("model 'linear' needs a basis"));
    }

    void guardRefusesFourierOnTenVariables() {
        // d = 3 on 1 output and 2 inputs: q = 1·4 + 2·3 = 10 variables, (1 + 2·2)^10 − 1 =
        // 9,765,624 functions: the linear model's N x N matrices can never fit.
        requirePlugins("fourier", "linear");
        const auto outcome =
            koopman::runFit(session_, request("fourier", "linear", 2, 3), plugins_->lookup());
        QCOMPARE(outcome.status, FitStatus::Refused);
        QCOMPARE(qint64(outcome.dims.basisDim.value_or(0)), qint64(9765624));
        const QString reason = QString::fromStdString(outcome.reason);
        QVERIFY2(reason.contains(QStringLiteral("9765624")), qPrintable(reason));
        QVERIFY2(reason.contains(QStringLiteral("available")), qPrintable(reason));
        QVERIFY2(reason.contains(QStringLiteral("sparse-fourier")), qPrintable(reason));
        QVERIFY(!outcome.model);
    }

    void maxMemoryRefusesAFitThatWouldOtherwiseRun() {
        requirePlugins("monomial", "linear");
        auto r = request("monomial", "linear", 2);
        QCOMPARE(koopman::runFit(session_, r, plugins_->lookup()).status, FitStatus::Ok);
        r.maxMemoryBytes = 1024.0;
        const auto refused = koopman::runFit(session_, r, plugins_->lookup());
        QCOMPARE(refused.status, FitStatus::Refused);
        QVERIFY2(QString::fromStdString(refused.reason).contains(QStringLiteral("1.00 KiB")),
                 qPrintable(QString::fromStdString(refused.reason)));
    }

    void maxSecondsRefusesAFitWhoseWorkIsTooLong() {
        requirePlugins("monomial", "linear");
        auto r = request("monomial", "linear", 2);
        const auto ok = koopman::runFit(session_, r, plugins_->lookup());
        QCOMPARE(ok.status, FitStatus::Ok);
        // A limit below the fit's own estimate (flops / nominal rate) refuses it, naming both.
        r.maxSeconds = 0.5 * koopman::estimatedSeconds(ok.estimate.flops);
        const auto refused = koopman::runFit(session_, r, plugins_->lookup());
        QCOMPARE(refused.status, FitStatus::Refused);
        const QString reason = QString::fromStdString(refused.reason);
        QVERIFY2(reason.contains(QStringLiteral("time limit")), qPrintable(reason));
        QVERIFY2(reason.contains(QStringLiteral("floating-point operations")), qPrintable(reason));
        QVERIFY(!refused.model);
        r.maxSeconds = 0.0; // no limit
        QCOMPARE(koopman::runFit(session_, r, plugins_->lookup()).status, FitStatus::Ok);
    }

    void savedModelReproducesTheTestNrmse() {
        requirePlugins("gaussian", "nonlinear");
        auto r = request("gaussian", "nonlinear", 3);
        r.config.seed = 5;
        const auto outcome = koopman::runFit(session_, r, plugins_->lookup());
        QCOMPARE(outcome.status, FitStatus::Ok);
        const nlohmann::json saved = koopman::savedModelJson(outcome, session_, "0.1.0");
        QCOMPARE(saved["format"].get<std::string>(), std::string("koopman-model"));
        QCOMPARE(saved["version"].get<int>(), 1);
        QCOMPARE(saved["workbench"].get<std::string>(), std::string("0.1.0"));
        KW_EXPECT_NEAR(saved["nrmse"]["test"].get<double>(), *outcome.test.nrmse, 0.0);

        // Through text, as a file would carry it.
        const auto loaded =
            koopman::loadSavedModel(nlohmann::json::parse(saved.dump()), plugins_->lookup());
        koopman::checkChannels(loaded, session_);
        // The config the fit recorded comes back whole (the seed, σ's default left unset).
        QVERIFY2(loaded.config == outcome.config, saved["config"].dump().c_str());
        QCOMPARE(loaded.model->config().seed, std::uint64_t(5));
        std::vector<Part> test;
        for (const Part& p : koopman::partsOf(session_, koopman::PartRole::Test))
            test.push_back(loaded.scaling.scalePart(p));
        const auto again = koopman::scoreFreeRun(*loaded.model, test);
        QVERIFY(kwtest::nearRelative(*again.nrmse, *outcome.test.nrmse, 1e-12));
    }

    void savedModelErrorsNameTheField() {
        requirePlugins("monomial", "linear");
        const auto outcome =
            koopman::runFit(session_, request("monomial", "linear", 2), plugins_->lookup());
        const nlohmann::json good = koopman::savedModelJson(outcome, session_);
        const auto errorFor = [&](const std::function<void(nlohmann::json&)>& spoil) {
            nlohmann::json j = good;
            spoil(j);
            return messageOf([&] { (void)koopman::loadSavedModel(j, plugins_->lookup()); });
        };
        QVERIFY(errorFor([](nlohmann::json& j) { j["format"] = "koopman-session"; })
                    .contains(QStringLiteral("'format'")));
        QVERIFY(errorFor([](nlohmann::json& j) { j["version"] = 2; })
                    .contains(QStringLiteral("'version'")));
        QVERIFY(errorFor([](nlohmann::json& j) { j.erase("scaling"); })
                    .contains(QStringLiteral("missing field 'scaling'")));
        QVERIFY(errorFor([](nlohmann::json& j) { j.erase("outputs"); })
                    .contains(QStringLiteral("missing field 'outputs'")));
        QVERIFY(errorFor([](nlohmann::json& j) { j["plugins"]["model"] = "nope"; })
                    .contains(QStringLiteral("'nope'")));
        QVERIFY(errorFor([](nlohmann::json& j) { j.erase("model"); })
                    .contains(QStringLiteral("missing field 'model'")));

        koopman::Session other = session_;
        other.outputs[0].name = "angle";
        const auto loaded = koopman::loadSavedModel(good, plugins_->lookup());
        const QString mismatch = messageOf([&] { koopman::checkChannels(loaded, other); });
        QVERIFY2(mismatch.contains(QStringLiteral("'angle'")), qPrintable(mismatch));

        koopman::FitOutcome refused;
        refused.status = FitStatus::Refused;
        QVERIFY_THROWS_EXCEPTION(koopman::InputError, (void)koopman::savedModelJson(refused, session_));
    }
};

QTEST_GUILESS_MAIN(FitRunnerTest)
#include "FitRunnerTest.moc"
