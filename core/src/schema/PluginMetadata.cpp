#include "koopman/schema/PluginMetadata.h"

#include "koopman/Error.h"

namespace koopman {

namespace {

std::string requireString(const nlohmann::json& j, const char* field) {
    if (!j.contains(field) || !j[field].is_string() || j[field].get<std::string>().empty())
        throw InputError(std::string("plugin metadata: field '") + field +
                         "' is missing or not a non-empty string");
    return j[field].get<std::string>();
}

} // namespace

PluginMetadata PluginMetadata::fromJson(const nlohmann::json& j) {
    if (!j.is_object())
        throw InputError("plugin metadata: not a JSON object");
    PluginMetadata m;
    m.id = requireString(j, "id");
    m.name = requireString(j, "name");
    m.kind = requireString(j, "kind");
    if (m.kind != "basis" && m.kind != "model")
        throw InputError("plugin metadata: kind must be 'basis' or 'model', got '" + m.kind + "'");
    m.version = j.value("version", std::string("0"));
    if (!j.contains("apiVersion") || !j["apiVersion"].is_number_integer())
        throw InputError("plugin metadata: field 'apiVersion' is missing or not an integer");
    m.apiVersion = j["apiVersion"].get<int>();
    m.description = j.value("description", std::string());
    if (j.contains("parameters"))
        m.parameters =
            ParameterSchema::fromJson(j["parameters"], m.id, "plugin metadata of '" + m.id + "'");
    return m;
}

nlohmann::json PluginMetadata::toJson() const {
    return {{"id", id},
            {"name", name},
            {"kind", kind},
            {"version", version},
            {"apiVersion", apiVersion},
            {"description", description},
            {"parameters", parameters.toJson()}};
}

} // namespace koopman
