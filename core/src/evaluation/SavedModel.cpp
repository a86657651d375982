#include "koopman/evaluation/SavedModel.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"

namespace koopman {

namespace {

nlohmann::json channelsJson(const ChannelList& channels) {
    nlohmann::json a = nlohmann::json::array();
    for (const Channel& c : channels)
        a.push_back({{"name", c.name}, {"unit", c.unit}});
    return a;
}

nlohmann::json nrmseOrNull(const PartSetScore& s) {
    return s.nrmse ? nlohmann::json(*s.nrmse) : nlohmann::json(nullptr);
}

/// The field `name` of `j`; InputError naming it (and `where`) when it is missing.
const nlohmann::json& field(const nlohmann::json& j, const std::string& name,
                            const std::string& where) {
    if (!j.is_object() || !j.contains(name))
        throw InputError(where + ": missing field '" + name + "'");
    return j.at(name);
}

std::string stringField(const nlohmann::json& j, const std::string& name,
                        const std::string& where) {
    const nlohmann::json& v = field(j, name, where);
    if (!v.is_string())
        throw InputError(where + ": field '" + name + "' must be a string");
    return v.get<std::string>();
}

ChannelList channelsFrom(const nlohmann::json& j, const std::string& name) {
    const nlohmann::json& list = field(j, name, "saved model");
    if (!list.is_array())
        throw InputError("saved model: field '" + name + "' must be an array of {name, unit}");
    ChannelList channels;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = "saved model: " + name + "[" + std::to_string(i) + "]";
        Channel c;
        c.name = stringField(list[i], "name", where);
        c.unit = list[i].contains("unit") && list[i]["unit"].is_string()
                     ? list[i]["unit"].get<std::string>()
                     : std::string();
        channels.push_back(std::move(c));
    }
    return channels;
}

void compareChannels(const ChannelList& expected, const ChannelList& actual,
                     const std::string& kind) {
    if (expected.size() != actual.size())
        throw InputError("the model was fitted on " + std::to_string(expected.size()) + " " +
                         kind + " channel(s) but the session has " +
                         std::to_string(actual.size()));
    for (std::size_t i = 0; i < expected.size(); ++i)
        if (expected[i].name != actual[i].name)
            throw InputError(kind + " channel " + std::to_string(i + 1) + ": the model expects '" +
                             expected[i].name + "' but the session has '" + actual[i].name + "'");
}

} // namespace

nlohmann::json savedModelJson(const FitOutcome& outcome, const Session& session,
                              const std::string& workbenchVersion) {
    if (!outcome.model)
        throw InputError("no model to save: the fit was " +
                         std::string(toString(outcome.status)) +
                         (outcome.reason.empty() ? std::string() : " (" + outcome.reason + ")"));
    nlohmann::json plugins{{"model", outcome.config.model}};
    plugins["basis"] = outcome.config.basis.empty() ? nlohmann::json(nullptr)
                                                    : nlohmann::json(outcome.config.basis);
    return {{"format", kSavedModelFormat},
            {"version", kSavedModelVersion},
            {"plugins", plugins},
            {"config", outcome.config.toJson()},
            {"model", outcome.model->toJson()},
            {"scaling", outcome.scaling.toJson()},
            {"inputs", channelsJson(session.inputs)},
            {"outputs", channelsJson(session.outputs)},
            {"delays", outcome.config.delays},
            {"sample_period", session.samplePeriod > 0.0 ? nlohmann::json(session.samplePeriod)
                                                          : nlohmann::json(nullptr)},
            {"nrmse", {{"train", nrmseOrNull(outcome.train)}, {"test", nrmseOrNull(outcome.test)}}},
            {"workbench", workbenchVersion.empty() ? std::string("unknown") : workbenchVersion}};
}

SavedModel loadSavedModel(const nlohmann::json& saved, const PluginLookup& plugins) {
    const std::string where = "saved model";
    if (!saved.is_object())
        throw InputError(where + ": expected a JSON object");
    const std::string format = stringField(saved, "format", where);
    if (format != kSavedModelFormat)
        throw InputError(where + ": field 'format' is '" + format + "', expected '" +
                         kSavedModelFormat + "'");
    const nlohmann::json& version = field(saved, "version", where);
    if (!version.is_number_integer())
        throw InputError(where + ": field 'version' must be an integer");
    if (version.get<int>() < 1 || version.get<int>() > kSavedModelVersion)
        throw InputError(where + ": field 'version' is " + std::to_string(version.get<int>()) +
                         "; this build reads version " + std::to_string(kSavedModelVersion));

    SavedModel out;
    const nlohmann::json& ids = field(saved, "plugins", where);
    out.modelId = stringField(ids, "model", where + ": plugins");
    if (ids.contains("basis") && ids["basis"].is_string())
        out.basisId = ids["basis"].get<std::string>();

    const ModelFactory* modelFactory = plugins.model ? plugins.model(out.modelId) : nullptr;
    if (!modelFactory)
        throw InputError(where + ": model plugin '" + out.modelId + "' is not loaded");
    const BasisFactory* basisFactory = nullptr;
    if (modelFactory->needsBasis()) {
        if (out.basisId.empty())
            throw InputError(where + ": missing field 'plugins.basis' for model '" + out.modelId +
                             "'");
        basisFactory = plugins.basis ? plugins.basis(out.basisId) : nullptr;
        if (!basisFactory)
            throw InputError(where + ": basis plugin '" + out.basisId + "' is not loaded");
    }

    out.inputs = channelsFrom(saved, "inputs");
    out.outputs = channelsFrom(saved, "outputs");
    try {
        out.scaling = Scaling::fromJson(field(saved, "scaling", where));
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(where + ": field 'scaling' is malformed (" + e.what() + ")");
    }
    if (out.scaling.inputs().size() != out.inputs.size() ||
        out.scaling.outputs().size() != out.outputs.size())
        throw InputError(where + ": field 'scaling' has " +
                         std::to_string(out.scaling.inputs().size()) + " inputs and " +
                         std::to_string(out.scaling.outputs().size()) + " outputs but 'inputs' " +
                         "and 'outputs' list " + std::to_string(out.inputs.size()) + " and " +
                         std::to_string(out.outputs.size()));
    try {
        out.model = modelFactory->load(field(saved, "model", where), basisFactory);
    } catch (const InputError& e) {
        throw InputError(where + ": field 'model': " + e.what());
    } catch (const NumericalError& e) {
        throw InputError(where + ": field 'model': " + e.what());
    } catch (const nlohmann::json::exception& e) {
        throw InputError(where + ": field 'model' is malformed (" + e.what() + ")");
    }
    if (!out.model)
        throw InputError(where + ": the '" + out.modelId + "' plugin could not rebuild the model");
    out.config = out.model->config();
    if (saved.contains("config"))
        out.config = ModelConfig::fromJson(saved["config"], where + ": field 'config'");
    out.config.inputs = static_cast<int>(out.inputs.size());
    out.config.outputs = static_cast<int>(out.outputs.size());
    out.nrmse = saved.value("nrmse", nlohmann::json::object());
    if (saved.contains("sample_period") && saved["sample_period"].is_number() &&
        saved["sample_period"].get<double>() > 0.0)
        out.samplePeriod = saved["sample_period"].get<double>();
    return out;
}

SavedModel loadSavedModelFile(const std::filesystem::path& file, const PluginLookup& plugins,
                              nlohmann::json* document) {
    // Regular file, size and nesting caps, 1e999 named by line and column (SafeInput.h).
    nlohmann::json saved = readJsonFile(file, kMaxDocumentBytes, file.string());
    const std::string place = printable(file.string());
    try {
        SavedModel model = loadSavedModel(saved, plugins);
        if (document)
            *document = std::move(saved);
        return model;
    } catch (const InputError& e) {
        throw InputError(place + ": " + printable(e.what()));
    } catch (const nlohmann::json::exception& e) {
        // A field of the wrong type or shape that no check above names.
        throw InputError(place + ": saved model is malformed (" + printable(e.what()) + ")");
    }
}

void checkChannels(const SavedModel& saved, const Session& session) {
    compareChannels(saved.inputs, session.inputs, "input");
    compareChannels(saved.outputs, session.outputs, "output");
}

} // namespace koopman
