#include "cli/ParameterOptions.h"

#include "cli/CliSupport.h"

#include "koopman/Error.h"

#include <algorithm>
#include <cctype>

namespace kwcli {

namespace {

using koopman::ParameterOwner;
using koopman::ParameterSpec;
using koopman::ParameterType;

const ParameterSpec* specOf(const kw::PluginEntry& plugin, const std::string& id) {
    return plugin.metadata.parameters.find(id);
}

ParameterOwner ownerOf(const kw::PluginEntry& plugin) {
    return plugin.metadata.kind == "basis" ? ParameterOwner::Basis : ParameterOwner::Model;
}

/// The schema's message for the command line: "--degree: expected …" instead of
/// "degree (ρ): expected …"; `context` ("basis 'monomial': ") goes after the option.
CliError optionError(const ParameterSpec& spec, const std::string& option,
                     const std::string& context, const koopman::InputError& e) {
    std::string why = e.what();
    const std::string name = spec.displayName();
    if (why.rfind(name + ": ", 0) == 0)
        why = why.substr(name.size() + 2);
    return CliError("--" + option + ": " + context + why);
}

std::string defaultText(const nlohmann::json& value) {
    if (value.is_null())
        return "none";
    return value.is_string() ? value.get<std::string>() : value.dump();
}

std::string valueName(const ParameterSpec& spec) {
    switch (spec.type) {
    case ParameterType::Enum: {
        std::string names;
        for (const std::string& c : spec.choices)
            names += (names.empty() ? "" : "|") + c;
        return names;
    }
    case ParameterType::Bool:
        return "true|false";
    default:
        break;
    }
    std::string name = spec.id;
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return name;
}

std::string joined(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& s : items)
        out += (out.empty() ? "" : ", ") + s;
    return out;
}

} // namespace

ParameterOptions::ParameterOptions(const kw::PluginRegistry& registry, std::set<std::string> skip) {
    for (const char* kind : {"model", "basis"})
        for (const kw::PluginEntry* plugin : registry.entries(kind))
            for (const ParameterSpec& spec : plugin->metadata.parameters) {
                if (skip.count(spec.id))
                    continue;
                auto it = std::find_if(options_.begin(), options_.end(),
                                       [&](const Option& o) { return o.id == spec.id; });
                if (it == options_.end())
                    it = options_.insert(options_.end(), Option{spec.id, {}});
                it->declaredBy.push_back(plugin);
            }
}

std::vector<std::string> ParameterOptions::ids() const {
    std::vector<std::string> out;
    for (const Option& o : options_)
        out.push_back(o.id);
    return out;
}

std::string ParameterOptions::helpText(const std::string& id) const {
    const auto it =
        std::find_if(options_.begin(), options_.end(), [&](const Option& o) { return o.id == id; });
    if (it == options_.end())
        return {};
    const ParameterSpec& first = *specOf(*it->declaredBy.front(), id);
    bool allModels = true, allBases = true, required = false, sameHelp = true;
    // Plugins that agree on the bounds and the default share one clause.
    std::vector<std::pair<std::string, std::vector<std::string>>> clauses;
    for (const kw::PluginEntry* plugin : it->declaredBy) {
        const ParameterSpec& spec = *specOf(*plugin, id);
        allModels = allModels && plugin->metadata.kind == "model";
        allBases = allBases && plugin->metadata.kind == "basis";
        required = required || spec.required;
        sameHelp = sameHelp && spec.help == first.help;
        const std::string bounds =
            spec.expectation() + ", default " + defaultText(spec.defaultValue);
        auto clause = std::find_if(clauses.begin(), clauses.end(),
                                   [&](const auto& c) { return c.first == bounds; });
        if (clause == clauses.end())
            clauses.push_back({bounds, {plugin->metadata.id}});
        else
            clause->second.push_back(plugin->metadata.id);
    }
    std::string text = allModels ? "Model parameter" : allBases ? "Basis parameter" : "Parameter";
    if (!first.label.empty() && first.label != id)
        text += " " + first.label;
    if (required)
        text += " (required)";
    text += " of ";
    for (std::size_t i = 0; i < clauses.size(); ++i)
        text += (i ? "; " : "") + joined(clauses[i].second) + ": " + clauses[i].first;
    text += ".";
    if (sameHelp && !first.help.empty())
        text += " " + first.help + ".";
    return text;
}

void ParameterOptions::addTo(QCommandLineParser& parser) const {
    for (const Option& o : options_)
        parser.addOption({QString::fromStdString(o.id), QString::fromStdString(helpText(o.id)),
                          QString::fromStdString(valueName(*specOf(*o.declaredBy.front(), o.id)))});
}

void ParameterOptions::applyToFit(const QCommandLineParser& parser, const kw::PluginEntry& model,
                                  const kw::PluginEntry* basis,
                                  koopman::ModelConfig& config) const {
    const std::string forModel = " for model '" + model.metadata.id + "'";
    for (const Option& o : options_) {
        const QString name = QString::fromStdString(o.id);
        const ParameterSpec* modelSpec = specOf(model, o.id);
        const ParameterSpec* basisSpec = basis ? specOf(*basis, o.id) : nullptr;
        if (!parser.isSet(name) || parser.value(name).trimmed().isEmpty()) {
            if ((modelSpec && modelSpec->required) || (basisSpec && basisSpec->required))
                throw CliError("--" + o.id + " is required" + forModel);
            continue;
        }
        if (!modelSpec && !basisSpec) {
            printError(QString::fromStdString(
                "warning: --" + o.id + " is ignored by model '" + model.metadata.id + "'" +
                (basis ? " and basis '" + basis->metadata.id + "'" : std::string(" (no basis)"))));
            continue;
        }
        const std::string text = parser.value(name).toStdString();
        for (const auto& [spec, owner] : {std::pair{modelSpec, ParameterOwner::Model},
                                          std::pair{basisSpec, ParameterOwner::Basis}}) {
            if (!spec)
                continue;
            nlohmann::json value;
            try {
                value = spec->parse(text);
            } catch (const koopman::InputError& e) {
                throw optionError(*spec, o.id, "", e);
            }
            koopman::setParameter(config, owner, o.id, value);
        }
    }
}

void ParameterOptions::applyToSweep(const QCommandLineParser& parser,
                                    const std::vector<const kw::PluginEntry*>& models,
                                    const std::vector<const kw::PluginEntry*>& bases,
                                    koopman::ModelConfig& common) const {
    std::vector<const kw::PluginEntry*> swept = models;
    swept.insert(swept.end(), bases.begin(), bases.end());
    for (const Option& o : options_) {
        const QString name = QString::fromStdString(o.id);
        if (!parser.isSet(name))
            continue;
        const std::string text = parser.value(name).toStdString();
        bool used = false;
        for (const kw::PluginEntry* plugin : swept) {
            const ParameterSpec* spec = specOf(*plugin, o.id);
            if (!spec)
                continue;
            nlohmann::json value;
            try {
                value = spec->parse(text);
            } catch (const koopman::InputError& e) {
                throw optionError(*spec, o.id,
                                  plugin->metadata.kind + " '" + plugin->metadata.id + "': ", e);
            }
            koopman::setParameter(common, ownerOf(*plugin), o.id, value);
            used = true;
        }
        if (!used)
            printError(QString::fromStdString("warning: --" + o.id +
                                              " is ignored: no swept model or basis has it"));
    }
}

void checkAgainstSchema(const kw::PluginEntry& plugin, const std::string& id,
                        const nlohmann::json& value, const std::string& option) {
    const ParameterSpec* spec = specOf(plugin, id);
    if (!spec)
        return;
    try {
        (void)spec->validate(value);
    } catch (const koopman::InputError& e) {
        throw optionError(*spec, option,
                          plugin.metadata.kind + " '" + plugin.metadata.id + "': ", e);
    }
}

} // namespace kwcli
