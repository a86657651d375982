#pragma once
/// @file ParameterOptions.h
/// @brief The command-line options of `fit` and `sweep` generated from the plugins'
/// parameter schemas (docs/parameters.md): one `--<id>` per parameter id any loaded plugin
/// declares, its help listing every plugin's bounds and default, its value checked against
/// the schema of the plugin that reads it. No bound is written here.
#include "koopman/models/ModelConfig.h"
#include "koopman/schema/FitParameters.h"
#include "registry/PluginRegistry.h"

#include <QCommandLineParser>

#include <set>
#include <string>
#include <vector>

namespace kwcli {

class ParameterOptions {
public:
    /// Every parameter of every plugin in `registry`, except the ids in `skip` (the sweep
    /// has ranges of its own for degree and delays).
    explicit ParameterOptions(const kw::PluginRegistry& registry, std::set<std::string> skip = {});

    /// Adds one option per parameter id, in the order the plugins declare them (models
    /// first), with the help text of helpText().
    void addTo(QCommandLineParser& parser) const;
    /// "Model parameter d of bilinear, linear, nonlinear, ssm: an integer in 0…50, default 1."
    [[nodiscard]] std::string helpText(const std::string& id) const;
    /// The ids, in option order.
    [[nodiscard]] std::vector<std::string> ids() const;

    /// `fit`: stores every option the user set into `config`, checked against the schema of
    /// the chosen model (and basis, null for a model without one). An option neither plugin
    /// declares is a warning on stderr, as is one for a basis when the model has none. A
    /// required parameter that is not set, or a bad value, is a CliError naming the option.
    void applyToFit(const QCommandLineParser& parser, const kw::PluginEntry& model,
                    const kw::PluginEntry* basis, koopman::ModelConfig& config) const;

    /// `sweep`: stores every option the user set into the common config of all cells,
    /// checked against the schema of every swept plugin that declares it; an option no swept
    /// plugin declares is a warning.
    void applyToSweep(const QCommandLineParser& parser,
                      const std::vector<const kw::PluginEntry*>& models,
                      const std::vector<const kw::PluginEntry*>& bases,
                      koopman::ModelConfig& common) const;

private:
    /// @brief One option: the id and every plugin that declares it.
    struct Option {
        std::string id;
        std::vector<const kw::PluginEntry*> declaredBy;
    };
    std::vector<Option> options_;
};

/// Checks a value the CLI has for parameter `id` (a range end of `--degrees`, say) against
/// `plugin`'s schema; a CliError "--<option>: basis 'monomial': expected an integer in
/// 1…12, got 20" when it is out of bounds. A plugin that does not declare `id` accepts all.
void checkAgainstSchema(const kw::PluginEntry& plugin, const std::string& id,
                        const nlohmann::json& value, const std::string& option);

} // namespace kwcli
