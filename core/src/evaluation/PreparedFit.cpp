#include "PreparedFit.h"

#include "koopman/Error.h"
#include "koopman/schema/FitParameters.h"

namespace koopman::detail {

namespace {

std::string knownIds(const PluginLookup& plugins, const std::string& kind) {
    if (!plugins.ids)
        return {};
    std::string list;
    for (const std::string& id : plugins.ids(kind))
        list += (list.empty() ? "" : ", ") + id;
    return list.empty() ? " (none loaded)" : " (known: " + list + ")";
}

} // namespace

PreparedFit prepareFit(const ModelConfig& config, int inputs, int outputs,
                       const PluginLookup& plugins) {
    PreparedFit fit;
    fit.config = config;
    fit.config.inputs = inputs;
    fit.config.outputs = outputs;
    fit.model = plugins.model ? plugins.model(fit.config.model) : nullptr;
    if (!fit.model)
        throw InputError("unknown model '" + fit.config.model + "'" + knownIds(plugins, "model"));
    if (fit.model->needsBasis()) {
        if (fit.config.basis.empty())
            throw InputError("model '" + fit.config.model + "' needs a basis");
        fit.basis = plugins.basis ? plugins.basis(fit.config.basis) : nullptr;
        if (!fit.basis)
            throw InputError("unknown basis '" + fit.config.basis + "'" +
                             knownIds(plugins, "basis"));
    } else {
        fit.config.basis.clear(); // an LTI model has no lifting: record none
        fit.config.basisParams = nlohmann::json::object();
    }
    if (!plugins.metadata)
        return fit;
    const PluginMetadata* model = plugins.metadata("model", fit.config.model);
    const PluginMetadata* basis = fit.basis ? plugins.metadata("basis", fit.config.basis) : nullptr;
    if (!model || (fit.basis && !basis))
        return fit;
    validateParameters(fit.config, *model, basis);
    keepDeclaredParameters(fit.config, *model, basis);
    return fit;
}

} // namespace koopman::detail
