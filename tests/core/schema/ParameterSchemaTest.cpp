// The parameter schema: validate() and parse() name the parameter by id and label and say
// the bounds, exclusive bounds hold, metadata of apiVersion 1 without the new fields still
// reads, and the real plugins' metadata agrees with the defaults of ModelConfig.
#include "koopman/schema/ParameterSchema.h"
#include "koopman/Error.h"
#include "koopman/models/ModelConfig.h"
#include "koopman/schema/FitParameters.h"
#include "registry/PluginRegistry.h"

#include <QtTest>

#include <nlohmann/json.hpp>

using koopman::InputError;
using koopman::ParameterSpec;
using nlohmann::json;

namespace {

ParameterSpec spec(const json& j) {
    return ParameterSpec::fromJson(j, "test");
}

/// The message of the InputError `f` throws, or "" when it throws none.
template <class F> QString messageOf(F f) {
    try {
        f();
    } catch (const InputError& e) {
        return QString::fromUtf8(e.what());
    }
    return {};
}

const json kDegree = {{"name", "degree"}, {"label", "ρ"}, {"type", "int"},   {"default", 2},
                      {"min", 1},         {"max", 12},    {"required", true}};
const json kSigma = {{"name", "sigma"}, {"label", "σ"}, {"type", "double"},
                     {"default", 1.0},  {"min", 0},     {"minExclusive", true}};

} // namespace

class ParameterSchemaTest : public QObject {
    Q_OBJECT

private slots:
    void messagesNameIdAndLabelAndTheBounds() {
        const ParameterSpec degree = spec(kDegree);
        QCOMPARE(messageOf([&] { (void)degree.validate(20); }),
                 QStringLiteral("degree (ρ): expected an integer in 1…12, got 20"));
        QCOMPARE(messageOf([&] { (void)degree.parse("two"); }),
                 QStringLiteral("degree (ρ): expected an integer in 1…12, got 'two'"));
        QCOMPARE(messageOf([&] { (void)degree.validate(2.5); }),
                 QStringLiteral("degree (ρ): expected an integer in 1…12, got 2.5"));
        QVERIFY(!messageOf([&] { (void)degree.validate(0); }).isEmpty());
        QCOMPARE(degree.validate(12), json(12));
        QCOMPARE(degree.validate(3.0), json(3)); // an integral number is the integer it spells
        QCOMPARE(degree.parse(" 7 "), json(7));
        QVERIFY(degree.required);
        // No message names a command-line flag.
        QVERIFY(!messageOf([&] { (void)degree.validate(20); }).contains(QStringLiteral("--")));
    }

    void exclusiveBoundsAreExclusive() {
        const ParameterSpec sigma = spec(kSigma);
        QCOMPARE(QString::fromStdString(sigma.expectation()), QStringLiteral("a number > 0"));
        QCOMPARE(messageOf([&] { (void)sigma.validate(0.0); }),
                 QStringLiteral("sigma (σ): expected a number > 0, got 0.0"));
        QCOMPARE(sigma.validate(1e-9), json(1e-9));
        QCOMPARE(sigma.parse("0.7"), json(0.7));
        QVERIFY(!messageOf([&] { (void)sigma.parse("inf"); }).isEmpty());
        const ParameterSpec open = spec(
            {{"name", "f"}, {"type", "double"}, {"min", 0}, {"max", 1}, {"maxExclusive", true}});
        QCOMPARE(QString::fromStdString(open.expectation()),
                 QStringLiteral("a number >= 0 and < 1"));
        QVERIFY(!messageOf([&] { (void)open.validate(1.0); }).isEmpty());
        QCOMPARE(open.validate(0), json(0.0));
    }

    void enumsBoolsAndStrings() {
        const ParameterSpec rollout = spec({{"name", "rollout"},
                                            {"type", "enum"},
                                            {"default", "lifted"},
                                            {"choices", {"lifted", "relifted"}}});
        QCOMPARE(messageOf([&] { (void)rollout.parse("sideways"); }),
                 QStringLiteral("rollout: expected one of lifted, relifted, got 'sideways'"));
        QCOMPARE(rollout.parse("relifted"), json("relifted"));
        const ParameterSpec flag = spec({{"name", "flag"}, {"type", "bool"}});
        QCOMPARE(flag.parse("true"), json(true));
        QCOMPARE(flag.parse("0"), json(false));
        QVERIFY(!messageOf([&] { (void)flag.validate(1); }).isEmpty());
        const ParameterSpec name = spec({{"name", "name"}, {"type", "string"}});
        QCOMPARE(name.validate("x"), json("x"));
    }

    void badMetadataIsRefusedNamingTheEntry() {
        QVERIFY(messageOf([] { (void)spec({{"type", "int"}}); }).contains(QStringLiteral("name")));
        QVERIFY(messageOf([] {
                    (void)spec({{"name", "x"}, {"type", "complex"}});
                }).contains(QStringLiteral("complex")));
        QVERIFY(messageOf([] {
                    (void)spec({{"name", "x"}, {"type", "enum"}});
                }).contains(QStringLiteral("choices")));
        QVERIFY(messageOf([] {
                    (void)spec({{"name", "x"}, {"type", "int"}, {"default", 0}, {"min", 1}});
                }).contains(QStringLiteral("default")));
        QVERIFY(messageOf([] {
                    (void)koopman::ParameterSchema::fromJson(
                        json::array(
                            {{{"name", "x"}, {"type", "int"}}, {{"name", "x"}, {"type", "int"}}}),
                        "p", "test");
                }).contains(QStringLiteral("twice")));
    }

    void apiVersionOneMetadataStillReads() {
        // The fields of the first landing only: no label, unit, exclusive bounds or required.
        const json old = json::parse(R"({"id": "old", "name": "Old", "kind": "basis",
            "version": "1.0", "apiVersion": 1, "parameters": [
            {"name": "degree", "type": "int", "default": 2, "min": 1, "max": 5,
             "description": "rho"},
            {"name": "mode", "type": "enum", "default": "a", "choices": ["a", "b"]}]})");
        const koopman::PluginMetadata m = koopman::PluginMetadata::fromJson(old);
        QCOMPARE(m.parameters.size(), std::size_t(2));
        QCOMPARE(m.parameters[0].displayName(), std::string("degree"));
        QCOMPARE(m.parameters[0].help, std::string("rho"));
        QCOMPARE(m.parameters[0].appliesTo, std::vector<std::string>{"old"});
        QVERIFY(!m.parameters[0].required);
        // and writes what it read
        const koopman::PluginMetadata again = koopman::PluginMetadata::fromJson(m.toJson());
        QCOMPARE(again.parameters.toJson(), m.parameters.toJson());
    }

    void parametersLiveWhereTheirOwnerSays() {
        koopman::ModelConfig c;
        using koopman::ParameterOwner;
        koopman::setParameter(c, ParameterOwner::Model, "order", 4);
        koopman::setParameter(c, ParameterOwner::Basis, "sigma", 0.5);
        koopman::setParameter(c, ParameterOwner::Basis, "seed", 9); // a member, whoever declares
        koopman::setParameter(c, ParameterOwner::Model, "delays", 3);
        koopman::setParameter(c, ParameterOwner::Model, "rollout", "relifted");
        QCOMPARE(c.modelParams, json({{"order", 4}}));
        QCOMPARE(c.basisParams, json({{"sigma", 0.5}}));
        QCOMPARE(c.seed, std::uint64_t(9));
        QCOMPARE(c.delays, 3);
        QCOMPARE(c.rollout, koopman::Rollout::Relifted);
        QCOMPARE(koopman::parameterValue(c, ParameterOwner::Basis, "seed"), json(9));
        QVERIFY(koopman::parameterValue(c, ParameterOwner::Basis, "order").is_null());
        koopman::setParameter(c, ParameterOwner::Model, "order", nullptr);
        QVERIFY(c.modelParams.empty());
    }

    void realMetadataAgreesWithTheConfigDefaults() {
        kw::PluginRegistry registry({QStringLiteral(KW_PLUGIN_DIR)});
        registry.load();
        if (registry.entries("model").empty() || registry.entries("basis").empty())
            QSKIP("the plugins are not built");
        const koopman::ModelConfig defaults;
        int checked = 0;
        for (const char* kind : {"model", "basis"})
            for (const kw::PluginEntry* e : registry.entries(kind)) {
                const auto owner = std::string(kind) == "model" ? koopman::ParameterOwner::Model
                                                                : koopman::ParameterOwner::Basis;
                for (const ParameterSpec& p : e->metadata.parameters) {
                    QVERIFY2(!p.help.empty(), p.id.c_str());
                    // A member's default in the metadata is the one ModelConfig starts with.
                    if (koopman::isConfigField(p.id)) {
                        QCOMPARE(p.defaultValue, koopman::parameterValue(defaults, owner, p.id));
                        ++checked;
                    }
                    if (p.id == "degree")
                        QVERIFY2(p.required && p.label == "ρ", e->metadata.id.c_str());
                    if (p.id == "sigma")
                        QVERIFY(p.minExclusive && *p.min == 0.0);
                }
            }
        QVERIFY(checked >= 5);
    }
};

QTEST_GUILESS_MAIN(ParameterSchemaTest)
#include "ParameterSchemaTest.moc"
