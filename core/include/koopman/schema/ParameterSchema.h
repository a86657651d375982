#pragma once
/// @file ParameterSchema.h
/// @brief The one description of a plugin's parameters, read from its metadata JSON: what
/// the CLI turns into options, the GUI into widgets, and what every fit is validated against.
///
/// One entry of a plugin's `"parameters"` array (docs/parameters.md):
/// ```json
/// { "name": "sigma", "label": "σ", "type": "double", "default": 1.0,
///   "min": 0, "minExclusive": true, "unit": "", "description": "…" }
/// ```
/// `name`, `type` are required; everything else ("label", "default", "min", "max",
/// "minExclusive", "maxExclusive", "choices", "unit", "required", "description") is optional
/// (apiVersion 1 files that carry only name/type/default/min/max/choices/description read
/// unchanged).
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace koopman {

enum class ParameterType { Int, Double, Bool, Enum, String };

/// "int", "double", "bool", "enum", "string".
[[nodiscard]] const char* toString(ParameterType type);
/// The inverse of toString; nullopt for anything else.
[[nodiscard]] std::optional<ParameterType> parameterTypeFromString(const std::string& text);

/// @brief One parameter of a basis or model plugin.
struct ParameterSpec {
    std::string id;    ///< the key in ModelConfig ("degree", "sigma", "order", "delays", …)
    std::string label; ///< the symbol of METHOD.md ("ρ", "σ", "n_x"); empty: none
    ParameterType type = ParameterType::Double;
    nlohmann::json defaultValue; ///< what the plugin uses when the parameter is not set
    std::optional<double> min;
    std::optional<double> max;
    bool minExclusive = false; ///< min itself is not allowed (σ > 0)
    bool maxExclusive = false;
    /// The user must give it (the basis degree ρ): the default only seeds a widget.
    bool required = false;
    std::vector<std::string> choices; ///< the values of an enum
    std::string unit;                 ///< of the value; empty for pure numbers
    std::string help;                 ///< one or two sentences (the metadata's "description")
    /// Ids of the plugins that declare this parameter. A plugin's own schema holds just its
    /// id; PluginCatalogue-style merges (the CLI's options) list every declaring plugin.
    std::vector<std::string> appliesTo;

    /// "degree (ρ)", or just the id when there is no label: how every message names it.
    [[nodiscard]] std::string displayName() const;
    /// What a valid value is, in words: "an integer in 1…12", "a number > 0",
    /// "an integer >= 0", "one of lifted, relifted", "true or false", "a string".
    [[nodiscard]] std::string expectation() const;
    /// `value` if it is valid (an integral double is returned as the integer it spells);
    /// throws InputError "degree (ρ): expected an integer in 1…12, got 20" otherwise.
    [[nodiscard]] nlohmann::json validate(const nlohmann::json& value) const;
    /// Parses typed text ("20", "0.7", "true", "relifted") and validates it; throws
    /// InputError naming the parameter and quoting the text.
    [[nodiscard]] nlohmann::json parse(const std::string& text) const;

    /// One entry of a metadata "parameters" array; `where` prefixes errors.
    [[nodiscard]] static ParameterSpec fromJson(const nlohmann::json& j, const std::string& where);
    [[nodiscard]] nlohmann::json toJson() const;
};

/// @brief A plugin's parameters in the order its metadata lists them.
struct ParameterSchema {
    std::vector<ParameterSpec> parameters;

    /// The parameter with this id, or null.
    [[nodiscard]] const ParameterSpec* find(const std::string& id) const;
    [[nodiscard]] bool empty() const { return parameters.empty(); }
    [[nodiscard]] std::size_t size() const { return parameters.size(); }
    [[nodiscard]] auto begin() const { return parameters.begin(); }
    [[nodiscard]] auto end() const { return parameters.end(); }
    [[nodiscard]] const ParameterSpec& operator[](std::size_t i) const { return parameters[i]; }

    /// A metadata "parameters" array. Every entry is tagged with `pluginId` in appliesTo.
    /// Throws InputError naming the entry for a bad one or a repeated id.
    [[nodiscard]] static ParameterSchema
    fromJson(const nlohmann::json& array, const std::string& pluginId, const std::string& where);
    [[nodiscard]] nlohmann::json toJson() const;
};

} // namespace koopman
