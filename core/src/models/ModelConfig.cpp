#include "koopman/models/ModelConfig.h"

#include "koopman/Error.h"

#include <cmath>

namespace koopman {

namespace {

/// Reads the fields of a serialized ModelConfig; every error names `where` and the field.
class FieldReader {
public:
    FieldReader(const nlohmann::json& j, std::string where) : j_(j), where_(std::move(where)) {}

    [[nodiscard]] bool has(const char* name) const {
        return j_.contains(name) && !j_[name].is_null();
    }
    [[noreturn]] void bad(const std::string& name, const std::string& why) const {
        throw InputError(where_ + ": field '" + name + "' " + why);
    }
    [[nodiscard]] std::string text(const char* name) const {
        if (!j_[name].is_string())
            bad(name, "must be a string, got " + j_[name].dump());
        return j_[name].get<std::string>();
    }
    [[nodiscard]] nlohmann::json object(const char* name) const {
        if (!j_[name].is_object())
            bad(name, "must be an object, got " + j_[name].dump());
        return j_[name];
    }
    [[nodiscard]] long long integer(const nlohmann::json& v, const std::string& name,
                                    long long max) const {
        const bool integral =
            v.is_number_integer() || (v.is_number_float() && std::isfinite(v.get<double>()) &&
                                      std::floor(v.get<double>()) == v.get<double>());
        if (!integral || v.get<double>() < 0 || v.get<double>() > double(max))
            bad(name, "must be an integer in 0…" + std::to_string(max) + ", got " + v.dump());
        return v.is_number_integer() ? v.get<long long>() : static_cast<long long>(v.get<double>());
    }
    [[nodiscard]] std::uint64_t seed(const nlohmann::json& v, const std::string& name) const {
        if (v.is_number_unsigned())
            return v.get<std::uint64_t>();
        return static_cast<std::uint64_t>(integer(v, name, 9007199254740992LL));
    }
    [[nodiscard]] const nlohmann::json& operator[](const char* name) const { return j_[name]; }

private:
    const nlohmann::json& j_;
    std::string where_;
};

} // namespace

const char* toString(Rollout r) {
    return r == Rollout::Lifted ? "lifted" : "relifted";
}

Rollout rolloutFromString(const std::string& s) {
    if (s == "lifted")
        return Rollout::Lifted;
    if (s == "relifted")
        return Rollout::Relifted;
    throw InputError("rollout: expected one of lifted, relifted, got '" + s + "'");
}

int ModelConfig::degree() const {
    const auto it = basisParams.find("degree");
    if (it == basisParams.end() || !it->is_number())
        return 1;
    return it->get<int>();
}

nlohmann::json ModelConfig::basisArguments() const {
    nlohmann::json args = basisParams.is_object() ? basisParams : nlohmann::json::object();
    args["seed"] = seed;
    return args;
}

nlohmann::json ModelConfig::toJson() const {
    nlohmann::json j{{"model", model}, {"delays", delays},
                     {"ridge", ridge}, {"rollout", toString(rollout)},
                     {"seed", seed},   {"model_params", modelParams}};
    if (!basis.empty()) {
        j["basis"] = basis;
        j["basis_params"] = basisParams;
        if (basisParams.contains("degree"))
            j["degree"] = basisParams["degree"];
    }
    return j;
}

ModelConfig ModelConfig::fromJson(const nlohmann::json& j, const std::string& where) {
    if (!j.is_object())
        throw InputError(where + ": expected a JSON object, got " + j.dump());
    const FieldReader f(j, where);
    ModelConfig c;
    if (f.has("model")) {
        c.model = f.text("model");
        if (c.model.empty())
            f.bad("model", "is empty");
    }
    if (f.has("basis"))
        c.basis = f.text("basis");
    if (f.has("delays"))
        c.delays = static_cast<int>(f.integer(f["delays"], "delays", 1000000));
    if (f.has("ridge")) {
        if (!f["ridge"].is_number() || !std::isfinite(f["ridge"].get<double>()) ||
            f["ridge"].get<double>() < 0.0)
            f.bad("ridge", "must be a number >= 0, got " + f["ridge"].dump());
        c.ridge = f["ridge"].get<double>();
    }
    if (f.has("rollout")) {
        const std::string text = f.text("rollout");
        if (text != "lifted" && text != "relifted")
            f.bad("rollout", "must be one of lifted, relifted, got '" + text + "'");
        c.rollout = rolloutFromString(text);
    }
    if (f.has("basis_params"))
        c.basisParams = f.object("basis_params");
    if (f.has("model_params")) {
        c.modelParams = f.object("model_params");
    } else if (f.has("order") && f["order"].is_number_integer() &&
               f["order"].get<long long>() > 0) {
        // Earlier builds wrote the SSM's requested order at the top level.
        c.modelParams["order"] = f["order"];
    }
    // Earlier builds kept the seed among the basis parameters; it is the fit's now.
    if (c.basisParams.contains("seed")) {
        if (!c.basisParams["seed"].is_null())
            c.seed = f.seed(c.basisParams["seed"], "basis_params.seed");
        c.basisParams.erase("seed");
    }
    if (f.has("seed"))
        c.seed = f.seed(f["seed"], "seed");
    // "degree" repeats basis_params.degree for readers of the contract; either one will do.
    if (f.has("degree")) {
        const nlohmann::json degree = f.integer(f["degree"], "degree", 1000000);
        if (!c.basisParams.contains("degree"))
            c.basisParams["degree"] = degree;
        else if (c.basisParams["degree"] != degree)
            f.bad("degree", "is " + degree.dump() + " but basis_params.degree is " +
                                c.basisParams["degree"].dump());
    }
    return c;
}

bool operator==(const ModelConfig& a, const ModelConfig& b) {
    return a.model == b.model && a.modelParams == b.modelParams && a.basis == b.basis &&
           a.basisParams == b.basisParams && a.delays == b.delays && a.ridge == b.ridge &&
           a.rollout == b.rollout && a.seed == b.seed && a.inputs == b.inputs &&
           a.outputs == b.outputs;
}

} // namespace koopman
