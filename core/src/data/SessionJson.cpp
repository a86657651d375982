#include "SessionJson.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"

#include <cmath>
#include <set>

namespace koopman::detail {

namespace {

const std::set<std::string> kSessionKeys{"format", "version", "name", "rig", "sample_period",
                                         "inputs", "outputs", "aux",  "runs"};
const std::set<std::string> kRunKeys{"name", "file", "role", "split", "gaps"};

std::string typeName(const nlohmann::json& j) {
    return j.type_name();
}

/// A value as a message quotes it: one line, cut when long.
std::string shown(const nlohmann::json& j) {
    return printable(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                     kMaxQuotedChars);
}

ChannelList channelsFromJson(const nlohmann::json& root, const char* key, bool required,
                             const std::string& place) {
    ChannelList channels;
    if (!root.contains(key)) {
        if (required)
            throw InputError(place + "missing field '" + key + "' (a list of channels)");
        return channels;
    }
    const nlohmann::json& list = root.at(key);
    if (!list.is_array())
        throw InputError(place + "field '" + key + "' must be a list of channels, not " +
                         typeName(list));
    for (std::size_t i = 0; i < list.size(); ++i) {
        const nlohmann::json& e = list[i];
        const std::string at = place + key + "[" + std::to_string(i) + "]: ";
        Channel c;
        if (e.is_string()) {
            c.name = e.get<std::string>();
        } else if (e.is_object() && e.contains("name") && e.at("name").is_string()) {
            c.name = e.at("name").get<std::string>();
            if (e.contains("unit")) {
                if (!e.at("unit").is_string())
                    throw InputError(at + "'unit' must be a string");
                c.unit = e.at("unit").get<std::string>();
            }
        } else {
            throw InputError(at + "a channel needs a string 'name'");
        }
        if (c.name.empty())
            throw InputError(at + "empty channel name");
        // A run file's header is split at commas without quoting, and a message must stay
        // one line: such a name could never match its column.
        for (const char ch : c.name)
            if (ch == ',' || ch == '"' || static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
                throw InputError(at + "channel name '" + printable(c.name) +
                                 "' holds a comma, a quote or a control character");
        channels.push_back(c);
    }
    return channels;
}

std::size_t wholeNumber(const nlohmann::json& v, const std::string& what) {
    if (v.is_number_unsigned())
        return v.get<std::size_t>();
    if (v.is_number_integer() && v.get<long long>() >= 0)
        return static_cast<std::size_t>(v.get<long long>());
    if (v.is_number_float()) {
        const double d = v.get<double>();
        if (d >= 0 && std::floor(d) == d && d < 1e15)
            return static_cast<std::size_t>(d);
    }
    throw InputError(what + " must be a whole number >= 0, got " + shown(v));
}

Run runFromJson(const nlohmann::json& e, std::size_t index, const std::string& place) {
    const std::string at = place + "runs[" + std::to_string(index) + "]: ";
    if (!e.is_object())
        throw InputError(at + "a run must be an object, not " + typeName(e));
    Run run;
    if (!e.contains("name") || !e.at("name").is_string() || e.at("name").get<std::string>().empty())
        throw InputError(at + "a run needs a non-empty string 'name'");
    run.name = e.at("name").get<std::string>();
    const std::string runAt = place + "run '" + printable(run.name) + "': ";
    if (!e.contains("file") || !e.at("file").is_string() || e.at("file").get<std::string>().empty())
        throw InputError(runAt + "needs a string 'file' (its CSV, relative to the session folder)");
    run.file = e.at("file").get<std::string>();

    const bool hasSplit = e.contains("split");
    std::string role;
    if (e.contains("role")) {
        if (!e.at("role").is_string())
            throw InputError(runAt + "'role' must be the string \"train\" or \"test\"");
        role = e.at("role").get<std::string>();
    }
    if (hasSplit) {
        if (!role.empty() && role != "split")
            throw InputError(runAt + "has both 'role' \"" + printable(role, kMaxQuotedChars) +
                             "\" and 'split': give one of them");
        run.role = RunRole::Split;
        run.split = wholeNumber(e.at("split"), runAt + "'split'");
    } else if (role == "train") {
        run.role = RunRole::Train;
    } else if (role == "test") {
        run.role = RunRole::Test;
    } else if (role.empty()) {
        throw InputError(runAt + "needs a 'role' (\"train\" or \"test\") or a 'split' index");
    } else {
        throw InputError(runAt + "unknown role \"" + printable(role, kMaxQuotedChars) +
                         "\" (expected \"train\" or \"test\")");
    }

    if (e.contains("gaps")) {
        const nlohmann::json& gaps = e.at("gaps");
        if (!gaps.is_array())
            throw InputError(runAt + "'gaps' must be a list of row indices");
        for (std::size_t g = 0; g < gaps.size(); ++g)
            run.gaps.push_back(wholeNumber(gaps[g], runAt + "gaps[" + std::to_string(g) + "]"));
    }
    for (auto it = e.begin(); it != e.end(); ++it)
        if (!kRunKeys.count(it.key()))
            run.extra[it.key()] = it.value();
    return run;
}

nlohmann::ordered_json channelsToJson(const ChannelList& channels) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const Channel& c : channels)
        list.push_back({{"name", c.name}, {"unit", c.unit}});
    return list;
}

/// Unknown keys keep their values exactly; ordered_json only changes how objects are ordered.
nlohmann::ordered_json toOrdered(const nlohmann::json& j) {
    return nlohmann::ordered_json::parse(j.dump());
}

} // namespace

nlohmann::json parseJsonText(const std::string& text, const std::string& displayName) {
    return parseJsonDocument(text, displayName);
}

Session sessionFromJson(const nlohmann::json& root, const std::string& displayName,
                        const std::string& defaultName) {
    const std::string place = printable(displayName) + ": ";
    if (!root.is_object())
        throw InputError(place + "must hold a JSON object, not " + typeName(root));
    if (root.contains("format") && (!root.at("format").is_string() ||
                                    root.at("format").get<std::string>() != "koopman-session"))
        throw InputError(place + "field 'format' is " + shown(root.at("format")) +
                         ", expected \"koopman-session\"");
    if (root.contains("version")) {
        const nlohmann::json& v = root.at("version");
        if (!v.is_number_integer() || v.get<long long>() < 1)
            throw InputError(place + "field 'version' must be a whole number >= 1, got " +
                             shown(v));
        if (v.get<long long>() > 1)
            throw InputError(place + "session format version " + shown(v) +
                             " is newer than this workbench reads (version 1)");
    }

    Session s;
    s.name = defaultName;
    if (root.contains("name")) {
        if (!root.at("name").is_string())
            throw InputError(place + "field 'name' must be a string");
        s.name = root.at("name").get<std::string>();
    }
    if (root.contains("rig")) {
        if (!root.at("rig").is_object())
            throw InputError(place + "field 'rig' must be an object ({\"kind\", \"description\"})");
        s.rig = root.at("rig");
    }
    if (root.contains("sample_period")) {
        const nlohmann::json& ts = root.at("sample_period");
        if (!ts.is_number() || !(ts.get<double>() > 0.0) || !std::isfinite(ts.get<double>()))
            throw InputError(place +
                             "field 'sample_period' must be a positive number of seconds, "
                             "got " +
                             shown(ts));
        s.samplePeriod = ts.get<double>();
    }
    s.inputs = channelsFromJson(root, "inputs", true, place);
    s.outputs = channelsFromJson(root, "outputs", true, place);
    s.aux = channelsFromJson(root, "aux", false, place);

    if (!root.contains("runs") || !root.at("runs").is_array())
        throw InputError(place + "missing field 'runs' (a list of runs)");
    const nlohmann::json& runs = root.at("runs");
    for (std::size_t i = 0; i < runs.size(); ++i)
        s.runs.push_back(runFromJson(runs[i], i, place));

    for (auto it = root.begin(); it != root.end(); ++it)
        if (!kSessionKeys.count(it.key()))
            s.extra[it.key()] = it.value();
    return s;
}

nlohmann::ordered_json sessionToJson(const Session& session,
                                     const std::vector<std::string>& runFiles) {
    nlohmann::ordered_json root;
    root["format"] = "koopman-session";
    root["version"] = 1;
    root["name"] = session.name;
    root["rig"] = toOrdered(session.rig.is_object() ? session.rig : nlohmann::json::object());
    if (session.samplePeriod > 0.0)
        root["sample_period"] = session.samplePeriod;
    root["inputs"] = channelsToJson(session.inputs);
    root["outputs"] = channelsToJson(session.outputs);
    if (!session.aux.empty())
        root["aux"] = channelsToJson(session.aux);
    nlohmann::ordered_json runs = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < session.runs.size(); ++i) {
        const Run& run = session.runs[i];
        nlohmann::ordered_json r;
        r["name"] = run.name;
        r["file"] = runFiles.at(i);
        if (run.role == RunRole::Split)
            r["split"] = run.split;
        else
            r["role"] = run.role == RunRole::Train ? "train" : "test";
        if (!run.gaps.empty())
            r["gaps"] = run.gaps;
        if (run.extra.is_object())
            for (auto it = run.extra.begin(); it != run.extra.end(); ++it)
                if (!kRunKeys.count(it.key()))
                    r[it.key()] = toOrdered(it.value());
        runs.push_back(std::move(r));
    }
    root["runs"] = std::move(runs);
    if (session.extra.is_object())
        for (auto it = session.extra.begin(); it != session.extra.end(); ++it)
            if (!kSessionKeys.count(it.key()))
                root[it.key()] = toOrdered(it.value());
    return root;
}

} // namespace koopman::detail
