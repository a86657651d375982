#include "koopman/evaluation/SweepParts.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/evaluation/OutcomeJson.h"
#include "koopman/evaluation/SavedModel.h"

#include <map>

namespace koopman {

namespace {

using nlohmann::json;

std::string nameOf(const SweepPartFile& part) {
    return printable(part.file);
}

[[noreturn]] void bad(const SweepPartFile& part, const std::string& what) {
    throw InputError(nameOf(part) + ": " + what);
}

/// The grid that must agree between parts: the request without `jobs` (a machine's choice).
json gridIdentity(const json& grid) {
    json g = grid;
    if (g.is_object())
        g.erase("jobs");
    return g;
}

/// The first top-level field in which two objects differ, for the message.
std::string firstDifference(const json& a, const json& b) {
    if (a.is_object() && b.is_object()) {
        for (const auto& [key, value] : a.items())
            if (!b.contains(key) || b[key] != value)
                return key;
        for (const auto& [key, value] : b.items())
            if (!a.contains(key))
                return key;
    }
    return "(the whole value)";
}

struct ShardOf {
    int index = 0;
    int count = 0;
};

/// Format, version and the shard of one part.
ShardOf checkHeader(const SweepPartFile& part) {
    const json& d = part.document;
    if (!d.is_object() || d.value("format", std::string()) != kSweepPartFormat)
        bad(part, std::string("not a sweep part (expected \"format\": \"") + kSweepPartFormat +
                      "\", as a shard of a sharded sweep writes it)");
    if (!d.contains("version") || !d["version"].is_number_integer() ||
        d["version"].get<int>() != kSweepPartVersion)
        bad(part, "sweep part version " + d.value("version", json()).dump() +
                      "; this build reads version " + std::to_string(kSweepPartVersion));
    for (const char* key : {"shard", "grid", "session", "cells", "cells_total"})
        if (!d.contains(key))
            bad(part, std::string("missing field '") + key + "'");
    const json& s = d["shard"];
    if (!s.is_object() || !s.contains("index") || !s.contains("count") ||
        !s["index"].is_number_integer() || !s["count"].is_number_integer() ||
        s["count"].get<int>() < 1 || s["index"].get<int>() < 1 ||
        s["index"].get<int>() > s["count"].get<int>())
        bad(part, "field 'shard' must be {index: I, count: N} with 1 <= I <= N");
    if (!d["cells"].is_array() || !d["cells_total"].is_number_unsigned())
        bad(part, "fields 'cells' (a list) or 'cells_total' (a count) are malformed");
    if (d.value("cancelled", false))
        bad(part, "this shard was cancelled before all its cells ran; run it again");
    return {s["index"].get<int>(), s["count"].get<int>()};
}

std::string shardText(const ShardOf& s) {
    return std::to_string(s.index) + "/" + std::to_string(s.count);
}

} // namespace

json sweepPartJson(const SweepResult& shard, const Session& session, const json& sessionIdentity,
                   const std::string& workbenchVersion, const std::string& commandLine) {
    json cells = json::array();
    for (const SweepCell& c : shard.cells) {
        json cell{{"position", c.position}, {"label", c.label()}, {"fit", c.outcome.toJson()}};
        // runSweep keeps the models of the shard's best cells and its baselines: the
        // globally best cell of a group is the best of its own shard, so its model is here.
        if (c.outcome.model)
            cell["model"] = savedModelJson(c.outcome, session, workbenchVersion);
        cells.push_back(std::move(cell));
    }
    return {{"format", kSweepPartFormat},
            {"version", kSweepPartVersion},
            {"shard", {{"index", shard.request.shard.index}, {"count", shard.request.shard.count}}},
            {"grid", toJson(shard.request)},
            {"session", sessionIdentity},
            {"cells_total", shard.totalCells},
            {"cells", std::move(cells)},
            {"seconds", shard.seconds},
            {"cancelled", shard.cancelled},
            {"workbench", workbenchVersion.empty() ? std::string("unknown") : workbenchVersion},
            {"command_line", commandLine}};
}

json commonSessionIdentity(const std::vector<SweepPartFile>& parts) {
    if (parts.empty())
        throw InputError("no PART.json given");
    const auto identity = [](const SweepPartFile& p) {
        json s = p.document.value("session", json());
        if (s.is_object())
            s.erase("path"); // the same session may sit at another path on another machine
        return s;
    };
    for (const SweepPartFile& p : parts)
        (void)checkHeader(p);
    const json first = identity(parts.front());
    for (const SweepPartFile& p : parts)
        if (identity(p) != first)
            bad(p, "it ran on another session than " + nameOf(parts.front()) + " (its '" +
                       firstDifference(identity(p), first) + "' differs)");
    return parts.front().document["session"];
}

SweepResult mergeSweepParts(const std::vector<SweepPartFile>& parts, const PluginLookup& plugins) {
    (void)commonSessionIdentity(parts); // headers and the one session
    const SweepPartFile& first = parts.front();
    const json grid = gridIdentity(first.document["grid"]);
    const ShardOf firstShard = checkHeader(first);
    std::map<int, const SweepPartFile*> byIndex;
    double seconds = 0.0;
    for (const SweepPartFile& p : parts) {
        const ShardOf s = checkHeader(p);
        if (gridIdentity(p.document["grid"]) != grid)
            bad(p, "its grid differs from " + nameOf(first) + "'s (field '" +
                       firstDifference(gridIdentity(p.document["grid"]), grid) +
                       "'): the parts are of different sweeps");
        if (s.count != firstShard.count)
            bad(p, "it is shard " + shardText(s) + " but " + nameOf(first) + " is shard " +
                       shardText(firstShard) + ": the parts are of different shardings");
        if (byIndex.count(s.index))
            bad(p, "shard " + shardText(s) + " is given twice (also " + nameOf(*byIndex[s.index]) +
                       ")");
        byIndex[s.index] = &p;
        seconds += p.document.value("seconds", 0.0);
    }
    for (int i = 1; i <= firstShard.count; ++i)
        if (!byIndex.count(i)) {
            std::string given;
            for (const auto& [index, p] : byIndex)
                given += (given.empty() ? "" : ", ") + nameOf(*p);
            throw InputError("shard " + shardText({i, firstShard.count}) +
                             " is missing (given: " + given + ")");
        }

    SweepResult result;
    try {
        result.request = sweepRequestFromJson(first.document["grid"], "grid");
        result.cells = planSweepCells(result.request, plugins);
    } catch (const InputError& e) {
        bad(first, e.what());
    }
    if (toJson(result.request) != first.document["grid"])
        bad(first, "its grid does not read back exactly (field '" +
                       firstDifference(toJson(result.request), first.document["grid"]) + "')");
    const std::size_t total = result.cells.size();
    for (const auto& [index, part] : byIndex) {
        const SweepPartFile& p = *part;
        if (p.document["cells_total"].get<std::size_t>() != total)
            bad(p, "it counts " + p.document["cells_total"].dump() + " cells in the grid, " +
                       "this build plans " + std::to_string(total));
        const std::vector<std::size_t> expected =
            shardPositions(total, SweepShard{index, firstShard.count});
        const json& cells = p.document["cells"];
        if (cells.size() != expected.size())
            bad(p, "it holds " + std::to_string(cells.size()) + " cells, shard " +
                       shardText({index, firstShard.count}) + " has " +
                       std::to_string(expected.size()));
        for (std::size_t k = 0; k < cells.size(); ++k) {
            const json& c = cells[k];
            const std::string where = "cells[" + std::to_string(k) + "]";
            if (!c.is_object() || !c.contains("position") || !c["position"].is_number_unsigned() ||
                c["position"].get<std::size_t>() != expected[k] || !c.contains("fit"))
                bad(p, where + " is not cell " + std::to_string(expected[k]) + " of shard " +
                           shardText({index, firstShard.count}));
            SweepCell& cell = result.cells[expected[k]];
            if (c.value("label", std::string()) != cell.label())
                bad(p, where + " is '" + printable(c.value("label", std::string())) +
                           "', the grid's cell there is '" + cell.label() + "'");
            FitOutcome outcome;
            try {
                outcome = fitOutcomeFromJson(c["fit"], where + ".fit");
            } catch (const InputError& e) {
                bad(p, e.what());
            }
            // The merged results are written from these outcomes: they must give back the
            // very JSON the shard wrote.
            if (outcome.toJson() != c["fit"])
                bad(p, where + ".fit does not read back exactly (field '" +
                           firstDifference(outcome.toJson(), c["fit"]) + "')");
            if (c.contains("model")) {
                try {
                    const SavedModel saved = loadSavedModel(c["model"], plugins);
                    outcome.model = saved.model;
                    outcome.scaling = saved.scaling;
                } catch (const InputError& e) {
                    bad(p, where + ".model: " + e.what());
                }
            }
            cell.outcome = std::move(outcome);
        }
    }
    markBestCells(result.cells);
    // As the unsharded sweep: models only for the best cells and the baselines.
    for (SweepCell& cell : result.cells)
        if (!cell.best && !cell.baseline)
            cell.outcome.model.reset();
    result.totalCells = total;
    result.seconds = seconds;
    return result;
}

} // namespace koopman
