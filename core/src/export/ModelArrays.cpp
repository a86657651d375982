#include "koopman/export/ModelArrays.h"

#include "koopman/Error.h"

#include <cctype>
#include <cmath>
#include <limits>

namespace koopman {

namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& field, const std::string& what) {
    throw InputError("saved model: field '" + field + "' " + what);
}

bool isMatrixObject(const json& j) {
    return j.is_object() && j.contains("rows") && j.contains("cols") && j.contains("data");
}

/// Appends the arrays of one group; names are made export-safe and unique within it.
class GroupBuilder {
public:
    GroupBuilder(ModelArrays& out, std::string group) : out_(out), group_(std::move(group)) {}

    ExportArray& add(const std::string& name, ExportArray::Kind kind,
                     std::vector<std::size_t> shape) {
        ExportArray a;
        a.group = group_;
        a.name = uniqueName(exportName(name));
        a.kind = kind;
        a.shape = std::move(shape);
        out_.arrays.push_back(std::move(a));
        return out_.arrays.back();
    }
    void real(const std::string& name, double v) {
        add(name, ExportArray::Kind::Real, {}).real = {v};
    }
    void integer(const std::string& name, std::int64_t v) {
        add(name, ExportArray::Kind::Integer, {}).integer = {v};
    }
    void text(const std::string& name, const std::string& v) {
        add(name, ExportArray::Kind::Text, {}).text = {v};
    }
    void texts(const std::string& name, const std::vector<std::string>& v) {
        add(name, ExportArray::Kind::TextList, {v.size()}).text = v;
    }

    /// Any JSON value: a matrix object, a stack of them, numbers, strings, lists and
    /// (flattened with "_") objects; nulls are left out. `where` names it in errors.
    void value(const std::string& name, const json& v, const std::string& where,
               std::size_t emptyColumns = 0) {
        if (v.is_null())
            return;
        if (isMatrixObject(v)) {
            json one = json::array(); // (not {v}: a braced json may copy v instead)
            one.push_back(v);
            return matrix(name, one, where, false);
        }
        if (v.is_object()) {
            for (const auto& [key, member] : v.items())
                value(name + "_" + key, member, where + "." + key);
            return;
        }
        if (v.is_string())
            return text(name, v.get<std::string>());
        if (v.is_boolean())
            return integer(name, v.get<bool>() ? 1 : 0);
        if (v.is_number_integer())
            return integerValue(name, v);
        if (v.is_number())
            return real(name, v.get<double>());
        // An array: of matrices, of strings, of numbers, or of rows of numbers.
        if (v.empty())
            return (void)add(name, ExportArray::Kind::Integer,
                             emptyColumns ? std::vector<std::size_t>{0, emptyColumns}
                                          : std::vector<std::size_t>{0});
        if (isMatrixObject(v.front()))
            return matrix(name, v, where, true);
        if (v.front().is_string()) {
            std::vector<std::string> list;
            for (const json& e : v) {
                if (!e.is_string())
                    bad(where, "mixes strings with other values");
                list.push_back(e.get<std::string>());
            }
            return texts(name, list);
        }
        if (v.front().is_array())
            return numberRows(name, v, where);
        numbers(name, v, {v.size()}, where);
    }

private:
    std::string uniqueName(const std::string& base) {
        std::string name = base;
        for (int k = 2; taken(name); ++k)
            name = base.substr(0, 60) + "_" + std::to_string(k);
        return name;
    }
    bool taken(const std::string& name) const {
        for (const ExportArray& a : out_.arrays)
            if (a.group == group_ && a.name == name)
                return true;
        return false;
    }

    void integerValue(const std::string& name, const json& v) {
        if (v.is_number_unsigned() &&
            v.get<std::uint64_t>() > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
            return text(name, v.dump()); // a 64-bit seed past int64: kept exactly, as digits
        integer(name, v.get<std::int64_t>());
    }

    /// Matrices {"rows", "cols", "data" (row-major)}: one (shape {rows, cols}) or a list of
    /// equal shape (a stack: {count, rows, cols}).
    void matrix(const std::string& name, const json& list, const std::string& where, bool stack) {
        std::size_t rows = 0, cols = 0;
        std::vector<double> data;
        for (std::size_t k = 0; k < list.size(); ++k) {
            const json& m = list[k];
            const std::string at = stack ? where + "[" + std::to_string(k) + "]" : where;
            if (!isMatrixObject(m) || !m["rows"].is_number_unsigned() ||
                !m["cols"].is_number_unsigned() || !m["data"].is_array())
                bad(at, "is not a matrix {rows, cols, data}");
            const std::size_t r = m["rows"].get<std::size_t>(), c = m["cols"].get<std::size_t>();
            if (k > 0 && (r != rows || c != cols))
                bad(at, "is " + std::to_string(r) + " x " + std::to_string(c) + ", the first is " +
                            std::to_string(rows) + " x " + std::to_string(cols));
            rows = r;
            cols = c;
            if (m["data"].size() != r * c)
                bad(at, "has " + std::to_string(m["data"].size()) + " values for " +
                            std::to_string(r) + " x " + std::to_string(c));
            for (const json& x : m["data"]) {
                if (!x.is_number())
                    bad(at, "holds a value that is not a number: " + x.dump());
                data.push_back(x.get<double>());
            }
        }
        std::vector<std::size_t> shape{rows, cols};
        if (stack)
            shape.insert(shape.begin(), list.size());
        add(name, ExportArray::Kind::Real, std::move(shape)).real = std::move(data);
    }

    /// A list of equally long lists of numbers: a matrix (exponent vectors, centers).
    void numberRows(const std::string& name, const json& rows, const std::string& where) {
        json flat = json::array();
        const std::size_t cols = rows.front().size();
        for (std::size_t r = 0; r < rows.size(); ++r) {
            if (!rows[r].is_array() || rows[r].size() != cols)
                bad(where + "[" + std::to_string(r) + "]",
                    "is not a list of " + std::to_string(cols) + " numbers like the first row");
            for (const json& x : rows[r])
                flat.push_back(x);
        }
        numbers(name, flat, {rows.size(), cols}, where);
    }

    /// Integers when every value is one, else doubles.
    void numbers(const std::string& name, const json& flat, std::vector<std::size_t> shape,
                 const std::string& where) {
        bool integers = true;
        for (const json& x : flat) {
            if (!x.is_number())
                bad(where, "holds a value that is not a number: " + x.dump());
            integers =
                integers && x.is_number_integer() &&
                !(x.is_number_unsigned() &&
                  x.get<std::uint64_t>() > std::uint64_t(std::numeric_limits<std::int64_t>::max()));
        }
        ExportArray& a = add(name, integers ? ExportArray::Kind::Integer : ExportArray::Kind::Real,
                             std::move(shape));
        for (const json& x : flat)
            if (integers)
                a.integer.push_back(x.get<std::int64_t>());
            else
                a.real.push_back(x.get<double>());
    }

    ModelArrays& out_;
    std::string group_;
};

const json& member(const json& j, const char* key) {
    if (!j.is_object() || !j.contains(key))
        throw InputError(std::string("saved model: missing field '") + key + "'");
    return j[key];
}

double numberOrNan(const json& j) {
    return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

void channels(GroupBuilder& g, const json& list, const char* role) {
    std::vector<std::string> names, units;
    if (!list.is_array())
        bad(role, "is not a list of channels");
    for (const json& c : list) {
        if (!c.is_object() || !c.contains("name") || !c["name"].is_string())
            bad(role, "holds a channel without a name");
        names.push_back(c["name"].get<std::string>());
        units.push_back(c.value("unit", std::string()));
    }
    g.texts(std::string(role).substr(0, std::string(role).size() - 1) + "_names", names);
    g.texts(std::string(role).substr(0, std::string(role).size() - 1) + "_units", units);
}

void scales(GroupBuilder& g, const json& scaling, const char* role) {
    const json& list = member(scaling, role);
    if (!list.is_array())
        bad(std::string("scaling.") + role, "is not a list");
    std::vector<double> center, half;
    for (const json& s : list) {
        if (!s.is_object() || !s.contains("center") || !s.contains("half") ||
            !s["center"].is_number() || !s["half"].is_number())
            bad(std::string("scaling.") + role, "holds an entry without numbers center and half");
        center.push_back(s["center"].get<double>());
        half.push_back(s["half"].get<double>());
    }
    const std::string prefix = std::string(role).substr(0, std::string(role).size() - 1);
    g.add(prefix + "_center", ExportArray::Kind::Real, {center.size()}).real = center;
    g.add(prefix + "_half", ExportArray::Kind::Real, {half.size()}).real = half;
}

} // namespace

std::size_t ExportArray::count() const {
    std::size_t n = 1;
    for (std::size_t d : shape)
        n *= d;
    return n;
}

const ExportArray* ModelArrays::find(const std::string& group, const std::string& name) const {
    for (const ExportArray& a : arrays)
        if (a.group == group && a.name == name)
            return &a;
    return nullptr;
}

std::vector<std::string> ModelArrays::groups() const {
    std::vector<std::string> out;
    for (const ExportArray& a : arrays) {
        bool seen = false;
        for (const std::string& g : out)
            seen = seen || g == a.group;
        if (!seen)
            out.push_back(a.group);
    }
    return out;
}

std::string exportName(const std::string& text) {
    std::string name;
    for (const unsigned char c : text)
        name += std::isalnum(c) && c < 0x80 ? char(c) : '_';
    if (name.empty() || !std::isalpha(static_cast<unsigned char>(name.front())))
        name = "x" + name;
    return name.substr(0, 63);
}

ModelArrays modelArraysOf(const json& saved) {
    if (!saved.is_object())
        throw InputError("saved model: expected a JSON object");
    if (saved.value("format", std::string()) != "koopman-model")
        bad("format", "is not \"koopman-model\"");
    const json& config = member(saved, "config");
    const json& model = member(saved, "model");
    if (!config.is_object() || !model.is_object())
        bad(config.is_object() ? "model" : "config", "is not an object");
    ModelArrays out;

    // What ksysid calls params: the sizes and the fit's parameters.
    GroupBuilder params(out, "params");
    params.integer("n", std::int64_t(member(saved, "outputs").size()));
    params.integer("m", std::int64_t(member(saved, "inputs").size()));
    params.integer("nd", config.value("delays", std::int64_t(1)));
    if (model.contains("lifted_dim") && model["lifted_dim"].is_number_integer())
        params.integer("N", model["lifted_dim"].get<std::int64_t>());
    params.real("Ts", numberOrNan(saved.value("sample_period", json())));
    for (const char* key : {"ridge", "rollout", "seed", "degree"})
        if (config.contains(key))
            params.value(key, config[key], std::string("config.") + key);
    for (const char* group : {"model_params", "basis_params"})
        if (config.contains(group) && config[group].is_object())
            for (const auto& [key, v] : config[group].items())
                if (key != "degree" && !out.find("params", exportName(key)))
                    params.value(key, v, std::string("config.") + group + "." + key);

    GroupBuilder plugins(out, "plugins");
    const json& ids = member(saved, "plugins");
    plugins.text("model", ids.value("model", std::string()));
    plugins.text("basis", ids.contains("basis") && ids["basis"].is_string()
                              ? ids["basis"].get<std::string>()
                              : std::string());

    GroupBuilder scaling(out, "scaling");
    scales(scaling, member(saved, "scaling"), "inputs");
    scales(scaling, member(saved, "scaling"), "outputs");

    GroupBuilder names(out, "channels");
    channels(names, member(saved, "inputs"), "inputs");
    channels(names, member(saved, "outputs"), "outputs");

    // The model's own JSON: its matrices wherever they are; the basis in a group of its own;
    // "parameters" repeat the config (params above).
    GroupBuilder matrices(out, "model");
    for (const auto& [key, v] : model.items())
        if (key != "basis" && key != "parameters")
            matrices.value(key, v, "model." + key);
    if (model.contains("basis") && model["basis"].is_object()) {
        const json& basis = model["basis"];
        GroupBuilder terms(out, "basis");
        const std::size_t variables = basis.value("variables", std::size_t(0));
        for (const auto& [key, v] : basis.items())
            terms.value(key, v, "model.basis." + key, variables);
    }

    GroupBuilder nrmse(out, "nrmse");
    const json scores = saved.value("nrmse", json::object());
    nrmse.real("train", numberOrNan(scores.value("train", json())));
    nrmse.real("test", numberOrNan(scores.value("test", json())));

    GroupBuilder meta(out, "meta");
    meta.text("format", "koopman-model");
    meta.value("version", member(saved, "version"), "version");
    meta.text("workbench", saved.value("workbench", std::string("unknown")));
    meta.text("model_json", saved.dump()); // the whole MODEL.json: nothing is lost
    return out;
}

} // namespace koopman
