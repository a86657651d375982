#include "koopman/schema/ParameterSchema.h"

#include "koopman/Error.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace koopman {

namespace {

/// A bound as a person writes it: "12", "0.5", "1e-06".
std::string numberText(double v) {
    if (std::floor(v) == v && std::fabs(v) < 1e15)
        return std::to_string(static_cast<long long>(v));
    std::ostringstream s;
    s.precision(15);
    s << v;
    return s.str();
}

std::string trimmed(const std::string& text) {
    const auto first = text.find_first_not_of(" \t\r\n");
    if (first == std::string::npos)
        return {};
    const auto last = text.find_last_not_of(" \t\r\n");
    return text.substr(first, last - first + 1);
}

bool isIntegral(const nlohmann::json& v) {
    if (v.is_number_integer())
        return true;
    if (!v.is_number_float())
        return false;
    const double d = v.get<double>();
    return std::isfinite(d) && std::floor(d) == d && std::fabs(d) < 9007199254740992.0;
}

/// The integral JSON number `v` as an integer JSON value (2.0 → 2).
nlohmann::json asInteger(const nlohmann::json& v) {
    if (v.is_number_integer())
        return v;
    return static_cast<long long>(v.get<double>());
}

std::string optionalString(const nlohmann::json& j, const char* field, const std::string& where) {
    if (!j.contains(field) || j[field].is_null())
        return {};
    if (!j[field].is_string())
        throw InputError(where + ": field '" + field + "' must be a string");
    return j[field].get<std::string>();
}

std::optional<double> optionalNumber(const nlohmann::json& j, const char* field,
                                     const std::string& where) {
    if (!j.contains(field) || j[field].is_null())
        return std::nullopt;
    if (!j[field].is_number() || !std::isfinite(j[field].get<double>()))
        throw InputError(where + ": field '" + field + "' must be a finite number");
    return j[field].get<double>();
}

bool optionalBool(const nlohmann::json& j, const char* field, const std::string& where) {
    if (!j.contains(field) || j[field].is_null())
        return false;
    if (!j[field].is_boolean())
        throw InputError(where + ": field '" + field + "' must be true or false");
    return j[field].get<bool>();
}

} // namespace

const char* toString(ParameterType type) {
    switch (type) {
    case ParameterType::Int:
        return "int";
    case ParameterType::Double:
        return "double";
    case ParameterType::Bool:
        return "bool";
    case ParameterType::Enum:
        return "enum";
    case ParameterType::String:
        return "string";
    }
    return "string";
}

std::optional<ParameterType> parameterTypeFromString(const std::string& text) {
    for (ParameterType t : {ParameterType::Int, ParameterType::Double, ParameterType::Bool,
                            ParameterType::Enum, ParameterType::String})
        if (text == toString(t))
            return t;
    return std::nullopt;
}

std::string ParameterSpec::displayName() const {
    return label.empty() || label == id ? id : id + " (" + label + ")";
}

std::string ParameterSpec::expectation() const {
    switch (type) {
    case ParameterType::Bool:
        return "true or false";
    case ParameterType::String:
        return "a string";
    case ParameterType::Enum: {
        std::string list;
        for (const std::string& c : choices)
            list += (list.empty() ? "" : ", ") + c;
        return "one of " + list;
    }
    case ParameterType::Int:
    case ParameterType::Double:
        break;
    }
    const std::string noun = type == ParameterType::Int ? "an integer" : "a number";
    if (min && max && !minExclusive && !maxExclusive)
        return noun + " in " + numberText(*min) + "…" + numberText(*max);
    std::string text = noun;
    if (min)
        text += (minExclusive ? " > " : " >= ") + numberText(*min);
    if (min && max)
        text += " and";
    if (max)
        text += (maxExclusive ? " < " : " <= ") + numberText(*max);
    return text;
}

nlohmann::json ParameterSpec::validate(const nlohmann::json& value) const {
    const auto fail = [&]() -> InputError {
        return InputError(displayName() + ": expected " + expectation() + ", got " + value.dump());
    };
    switch (type) {
    case ParameterType::Bool:
        if (!value.is_boolean())
            throw fail();
        return value;
    case ParameterType::String:
        if (!value.is_string())
            throw fail();
        return value;
    case ParameterType::Enum:
        if (!value.is_string() ||
            std::find(choices.begin(), choices.end(), value.get<std::string>()) == choices.end())
            throw fail();
        return value;
    case ParameterType::Int:
        if (!isIntegral(value))
            throw fail();
        break;
    case ParameterType::Double:
        if (!value.is_number() || !std::isfinite(value.get<double>()))
            throw fail();
        break;
    }
    const double v = value.get<double>();
    if (min && (minExclusive ? !(v > *min) : !(v >= *min)))
        throw fail();
    if (max && (maxExclusive ? !(v < *max) : !(v <= *max)))
        throw fail();
    return type == ParameterType::Int ? asInteger(value) : nlohmann::json(v);
}

nlohmann::json ParameterSpec::parse(const std::string& rawText) const {
    const std::string text = trimmed(rawText);
    const auto fail = [&]() -> InputError {
        return InputError(displayName() + ": expected " + expectation() + ", got '" + rawText +
                          "'");
    };
    if (type == ParameterType::Enum || type == ParameterType::String) {
        try {
            return validate(text);
        } catch (const InputError&) {
            throw fail();
        }
    }
    if (type == ParameterType::Bool) {
        if (text == "true" || text == "1" || text == "yes" || text == "on")
            return true;
        if (text == "false" || text == "0" || text == "no" || text == "off")
            return false;
        throw fail();
    }
    if (text.empty())
        throw fail();
    char* end = nullptr;
    errno = 0;
    nlohmann::json value;
    if (type == ParameterType::Int) {
        if (text[0] == '-') {
            const long long v = std::strtoll(text.c_str(), &end, 10);
            value = v;
        } else {
            const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
            value = v;
        }
    } else {
        value = std::strtod(text.c_str(), &end);
    }
    if (errno == ERANGE || end == nullptr || *end != '\0')
        throw fail();
    try {
        return validate(value);
    } catch (const InputError&) {
        throw fail();
    }
}

ParameterSpec ParameterSpec::fromJson(const nlohmann::json& j, const std::string& where) {
    if (!j.is_object())
        throw InputError(where + " is not an object");
    ParameterSpec p;
    p.id = optionalString(j, "name", where);
    if (p.id.empty())
        throw InputError(where + ": field 'name' is missing or not a non-empty string");
    const std::string here = where + " (" + p.id + ")";
    const std::string type = optionalString(j, "type", here);
    const auto parsed = parameterTypeFromString(type);
    if (!parsed)
        throw InputError(here + ": unknown type '" + type + "'");
    p.type = *parsed;
    p.label = optionalString(j, "label", here);
    p.unit = optionalString(j, "unit", here);
    p.help = optionalString(j, "description", here);
    p.min = optionalNumber(j, "min", here);
    p.max = optionalNumber(j, "max", here);
    p.minExclusive = optionalBool(j, "minExclusive", here);
    p.maxExclusive = optionalBool(j, "maxExclusive", here);
    p.required = optionalBool(j, "required", here);
    if ((p.minExclusive && !p.min) || (p.maxExclusive && !p.max))
        throw InputError(here + ": an exclusive bound needs the bound itself");
    if (p.min && p.max && *p.min > *p.max)
        throw InputError(here + ": min is greater than max");
    if (j.contains("choices")) {
        if (!j["choices"].is_array())
            throw InputError(here + ": field 'choices' must be an array of strings");
        for (const auto& c : j["choices"]) {
            if (!c.is_string())
                throw InputError(here + ": field 'choices' must be an array of strings");
            p.choices.push_back(c.get<std::string>());
        }
    }
    if (p.type == ParameterType::Enum && p.choices.empty())
        throw InputError(here + ": an enum needs 'choices'");
    if (j.contains("default") && !j["default"].is_null()) {
        try {
            p.defaultValue = p.validate(j["default"]);
        } catch (const InputError& e) {
            throw InputError(here + ": default: " + e.what());
        }
    }
    return p;
}

nlohmann::json ParameterSpec::toJson() const {
    nlohmann::json j{{"name", id}, {"type", toString(type)}, {"default", defaultValue}};
    if (!label.empty())
        j["label"] = label;
    if (min)
        j["min"] = *min;
    if (max)
        j["max"] = *max;
    if (minExclusive)
        j["minExclusive"] = true;
    if (maxExclusive)
        j["maxExclusive"] = true;
    if (required)
        j["required"] = true;
    if (!choices.empty())
        j["choices"] = choices;
    if (!unit.empty())
        j["unit"] = unit;
    if (!help.empty())
        j["description"] = help;
    return j;
}

const ParameterSpec* ParameterSchema::find(const std::string& id) const {
    for (const ParameterSpec& p : parameters)
        if (p.id == id)
            return &p;
    return nullptr;
}

ParameterSchema ParameterSchema::fromJson(const nlohmann::json& array, const std::string& pluginId,
                                          const std::string& where) {
    if (!array.is_array())
        throw InputError(where + ": 'parameters' is not an array");
    ParameterSchema schema;
    std::set<std::string> seen;
    for (std::size_t i = 0; i < array.size(); ++i) {
        ParameterSpec p =
            ParameterSpec::fromJson(array[i], where + ": parameters[" + std::to_string(i) + "]");
        if (!seen.insert(p.id).second)
            throw InputError(where + ": parameter '" + p.id + "' is listed twice");
        p.appliesTo = {pluginId};
        schema.parameters.push_back(std::move(p));
    }
    return schema;
}

nlohmann::json ParameterSchema::toJson() const {
    nlohmann::json a = nlohmann::json::array();
    for (const ParameterSpec& p : parameters)
        a.push_back(p.toJson());
    return a;
}

} // namespace koopman
