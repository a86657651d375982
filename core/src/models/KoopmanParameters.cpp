#include "koopman/models/KoopmanParameters.h"

#include "koopman/Error.h"

#include <cmath>
#include <string>

namespace koopman {

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& why) {
    throw InputError("saved model: field '" + field + "' " + why);
}

int intField(const nlohmann::json& params, const char* key, int min) {
    const std::string field = std::string("parameters.") + key;
    if (!params.contains(key))
        bad(field, "is missing");
    if (!params[key].is_number_integer())
        bad(field, "must be an integer");
    const auto v = params[key].get<long long>();
    if (v < min || v > 1000000)
        bad(field, "is out of range (" + std::to_string(v) + ")");
    return static_cast<int>(v);
}

} // namespace

nlohmann::json koopmanParametersJson(const ModelConfig& config) {
    nlohmann::json j = config.toJson();
    j["degree"] = config.degree(); // CONTRACT.md names it in every saved Koopman model
    j["inputs"] = config.inputs;
    j["outputs"] = config.outputs;
    return j;
}

ModelConfig koopmanConfigFromJson(KoopmanKind kind, const nlohmann::json& saved) {
    if (!saved.is_object())
        throw InputError("saved model: expected a JSON object");
    const std::string id = toString(kind);
    if (!saved.contains("model") || !saved["model"].is_string())
        bad("model", "is missing");
    if (saved["model"].get<std::string>() != id)
        bad("model", "is '" + saved["model"].get<std::string>() + "', expected '" + id + "'");
    if (!saved.contains("parameters") || !saved["parameters"].is_object())
        bad("parameters", "is missing or not an object");
    const auto& params = saved["parameters"];

    // The required fields, with the messages saved models have always had; then the one
    // reader of a config (ModelConfig::fromJson) takes every field, old layouts included.
    (void)intField(params, "delays", 0);
    if (!params.contains("ridge") || !params["ridge"].is_number() ||
        !std::isfinite(params["ridge"].get<double>()) || params["ridge"].get<double>() < 0.0)
        bad("parameters.ridge", "must be a number >= 0");
    if (!params.contains("rollout") || !params["rollout"].is_string())
        bad("parameters.rollout", "is missing");
    if (params.contains("basis_params") && !params["basis_params"].is_object())
        bad("parameters.basis_params", "must be an object");
    ModelConfig config = ModelConfig::fromJson(params, "saved model: parameters");
    config.model = id;
    config.inputs = intField(params, "inputs", 0);
    config.outputs = intField(params, "outputs", 1);
    config.basis.clear();
    if (saved.contains("basis") && saved["basis"].is_object() && saved["basis"].contains("id") &&
        saved["basis"]["id"].is_string())
        config.basis = saved["basis"]["id"].get<std::string>();
    return config;
}

} // namespace koopman
