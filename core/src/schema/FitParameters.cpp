#include "koopman/schema/FitParameters.h"

#include "koopman/Error.h"

#include <array>

namespace koopman {

namespace {

nlohmann::json& namespaceOf(ModelConfig& config, ParameterOwner owner) {
    nlohmann::json& params =
        owner == ParameterOwner::Model ? config.modelParams : config.basisParams;
    if (!params.is_object())
        params = nlohmann::json::object();
    return params;
}

void checkOwner(const ParameterSchema& schema, const ModelConfig& config, ParameterOwner owner) {
    for (const ParameterSpec& spec : schema) {
        const nlohmann::json value = parameterValue(config, owner, spec.id);
        if (!value.is_null())
            (void)spec.validate(value);
    }
}

} // namespace

bool isConfigField(const std::string& id) {
    static const std::array<const char*, 4> fields{"delays", "ridge", "rollout", "seed"};
    for (const char* f : fields)
        if (id == f)
            return true;
    return false;
}

void setParameter(ModelConfig& config, ParameterOwner owner, const std::string& id,
                  const nlohmann::json& value) {
    const ModelConfig defaults;
    const auto wrong = [&](const char* expected) {
        return InputError(id + ": expected " + expected + ", got " + value.dump());
    };
    if (id == "delays") {
        if (!value.is_null() && !value.is_number_integer())
            throw wrong("an integer");
        config.delays = value.is_null() ? defaults.delays : value.get<int>();
    } else if (id == "ridge") {
        if (!value.is_null() && !value.is_number())
            throw wrong("a number");
        config.ridge = value.is_null() ? defaults.ridge : value.get<double>();
    } else if (id == "rollout") {
        if (!value.is_null() && !value.is_string())
            throw wrong("one of lifted, relifted");
        config.rollout =
            value.is_null() ? defaults.rollout : rolloutFromString(value.get<std::string>());
    } else if (id == "seed") {
        if (!value.is_null() && !value.is_number_unsigned() &&
            !(value.is_number_integer() && value.get<long long>() >= 0))
            throw wrong("an integer >= 0");
        config.seed = value.is_null() ? defaults.seed : value.get<std::uint64_t>();
    } else if (value.is_null()) {
        namespaceOf(config, owner).erase(id);
    } else {
        namespaceOf(config, owner)[id] = value;
    }
}

nlohmann::json parameterValue(const ModelConfig& config, ParameterOwner owner,
                              const std::string& id) {
    if (id == "delays")
        return config.delays;
    if (id == "ridge")
        return config.ridge;
    if (id == "rollout")
        return toString(config.rollout);
    if (id == "seed")
        return config.seed;
    const nlohmann::json& params =
        owner == ParameterOwner::Model ? config.modelParams : config.basisParams;
    if (!params.is_object() || !params.contains(id))
        return nullptr;
    return params[id];
}

void keepDeclaredParameters(ModelConfig& config, const PluginMetadata& model,
                            const PluginMetadata* basis) {
    const auto keep = [](nlohmann::json& params, const ParameterSchema* schema) {
        if (!params.is_object()) {
            params = nlohmann::json::object();
            return;
        }
        nlohmann::json kept = nlohmann::json::object();
        for (auto it = params.begin(); it != params.end(); ++it)
            if (schema && schema->find(it.key()))
                kept[it.key()] = it.value();
        params = std::move(kept);
    };
    keep(config.modelParams, &model.parameters);
    keep(config.basisParams, basis ? &basis->parameters : nullptr);
}

void validateParameters(const ModelConfig& config, const PluginMetadata& model,
                        const PluginMetadata* basis) {
    checkOwner(model.parameters, config, ParameterOwner::Model);
    if (basis)
        checkOwner(basis->parameters, config, ParameterOwner::Basis);
}

} // namespace koopman
