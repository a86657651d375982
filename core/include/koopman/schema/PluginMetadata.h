#pragma once
/// @file PluginMetadata.h
/// @brief The JSON metadata every plugin carries (Q_PLUGIN_METADATA FILE), read by the
/// registry before a plugin is instantiated. Qt-free: the registry hands over the JSON.
///
/// ```json
/// { "id": "monomial", "name": "Monomial", "kind": "basis", "version": "1.0",
///   "apiVersion": 2, "description": "...",
///   "parameters": [ { "name": "degree", "label": "ρ", "type": "int", "default": 2,
///                     "min": 1, "max": 12, "description": "..." } ] }
/// ```
#include "koopman/schema/ParameterSchema.h"
#include "koopman/schema/PluginApiVersion.h" // a plugin whose apiVersion differs is skipped

#include <nlohmann/json.hpp>

#include <string>

namespace koopman {

struct PluginMetadata {
    std::string id;
    std::string name;
    std::string kind; ///< "basis" or "model"
    std::string version;
    int apiVersion = 0;
    std::string description;
    ParameterSchema parameters;

    /// Parses the metadata object; throws InputError naming the missing or bad field.
    [[nodiscard]] static PluginMetadata fromJson(const nlohmann::json& j);
    [[nodiscard]] nlohmann::json toJson() const;
};

} // namespace koopman
