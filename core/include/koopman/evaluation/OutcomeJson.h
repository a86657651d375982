#pragma once
/// @file OutcomeJson.h
/// @brief The exact inverses of the JSON a fit and a sweep request write (FitOutcome::toJson,
/// toJson(PartSetScore), toJson(SweepRequest)), without the fitted model: what a merged
/// sweep (SweepParts.h) rebuilds its cells from, so that writing them again gives the same
/// bytes. Numbers round-trip exactly (nlohmann writes the shortest text that reads back).
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/Sweep.h"

#include <nlohmann/json.hpp>

#include <string>

namespace koopman {

/// Inverse of toJson(PartSetScore). Throws InputError naming `where` and the field.
[[nodiscard]] PartSetScore partSetScoreFromJson(const nlohmann::json& j, const std::string& where);

/// Inverse of FitOutcome::toJson (model and scaling stay empty): toJson(fitOutcomeFromJson(j))
/// equals `j` for every object FitOutcome::toJson wrote. Throws InputError naming `where` and
/// the field.
[[nodiscard]] FitOutcome fitOutcomeFromJson(const nlohmann::json& j, const std::string& where);

/// Inverse of toJson(SweepRequest) (the machine's rate and the time limit are not in it).
/// Throws InputError naming `where` and the field.
[[nodiscard]] SweepRequest sweepRequestFromJson(const nlohmann::json& j, const std::string& where);

} // namespace koopman
