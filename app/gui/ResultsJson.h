#pragma once
/// @file ResultsJson.h
/// @brief Results read back from the JSON the core writes for them: a fit's `fit --json`
/// object (FitOutcome::toJson) and a sweep's results.json (SweepResult::toJson). Numbers,
/// statuses, dimensions and the best marks come back; fitted models do not (a row restored
/// this way draws no traces until it is fitted again).
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/Sweep.h"

#include <nlohmann/json.hpp>

namespace kw {

/// Inverse of ModelConfig::toJson. Throws koopman::InputError naming the field.
[[nodiscard]] koopman::ModelConfig modelConfigFromJson(const nlohmann::json& j);
/// Inverse of FitOutcome::toJson (without the model). Throws koopman::InputError naming the field.
[[nodiscard]] koopman::FitOutcome fitOutcomeFromJson(const nlohmann::json& j);
/// Inverse of SweepResult::toJson (without the models). Throws koopman::InputError naming the
/// field.
[[nodiscard]] koopman::SweepResult sweepResultFromJson(const nlohmann::json& j);

} // namespace kw
