#pragma once
/// @file KoopmanParameters.h
/// @brief The "parameters" object of a saved Koopman model, and the config read back from it.
#include "koopman/models/ModelConfig.h"
#include "koopman/models/ModelSizing.h"

#include <nlohmann/json.hpp>

namespace koopman {

/// ModelConfig::toJson() plus "degree", "inputs" and "outputs": {"model", "basis", "degree",
/// "delays", "ridge", "seed", "rollout", "inputs", "outputs", "basis_params", "model_params"}.
[[nodiscard]] nlohmann::json koopmanParametersJson(const ModelConfig& config);

/// The config of a saved model (its "model", "parameters" and "basis" id). Throws InputError
/// naming the field when one is missing or bad, or when "model" is not `kind`'s id.
[[nodiscard]] ModelConfig koopmanConfigFromJson(KoopmanKind kind, const nlohmann::json& saved);

} // namespace koopman
