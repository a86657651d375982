#pragma once
/// @file FitParameters.h
/// @brief Where each parameter of a plugin's schema lives in a ModelConfig, and the check of
/// a whole config against the schemas of its model and basis (docs/parameters.md).
#include "koopman/models/ModelConfig.h"
#include "koopman/schema/PluginMetadata.h"

#include <nlohmann/json.hpp>

#include <string>

namespace koopman {

/// Which plugin's metadata declares a parameter: its value goes to that plugin's namespace
/// (ModelConfig::modelParams or ::basisParams) unless it is a config field.
enum class ParameterOwner { Model, Basis };

/// True for "delays", "ridge", "rollout" and "seed": members of every ModelConfig, whichever
/// plugin declares them (the models declare the first three, the Gaussian basis the seed).
[[nodiscard]] bool isConfigField(const std::string& id);

/// Stores a value (validate it first) where `id` lives: a member, modelParams or basisParams.
/// A null value unsets a plugin parameter and resets a member to its default. Throws
/// InputError naming the parameter when a member gets a value of the wrong type.
void setParameter(ModelConfig& config, ParameterOwner owner, const std::string& id,
                  const nlohmann::json& value);

/// The value of `id` in `config`: a member's value, or the plugin parameter (null when unset).
[[nodiscard]] nlohmann::json parameterValue(const ModelConfig& config, ParameterOwner owner,
                                            const std::string& id);

/// Checks every parameter the model's (and the basis's, when not null) schema declares and
/// `config` holds with ParameterSpec::validate. Parameters no schema declares are left alone
/// (a sweep shares the Gaussian σ with cells of other bases). Throws the first InputError,
/// which names the parameter by id and label ("degree (ρ): expected an integer in 1…12,
/// got 20").
void validateParameters(const ModelConfig& config, const PluginMetadata& model,
                        const PluginMetadata* basis);

/// Drops from modelParams (basisParams) what the model's (basis's) schema does not declare,
/// so that a fit records only the parameters its plugins read. `basis` null: basisParams
/// are all dropped.
void keepDeclaredParameters(ModelConfig& config, const PluginMetadata& model,
                            const PluginMetadata* basis);

} // namespace koopman
