#include "koopman/evaluation/OutcomeJson.h"

#include "koopman/Error.h"

namespace koopman {

namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& where, const std::string& what) {
    throw InputError(where + ": " + what);
}

const json& member(const json& j, const char* key, const std::string& where) {
    if (!j.is_object() || !j.contains(key))
        bad(where, std::string("missing field '") + key + "'");
    return j[key];
}

std::optional<double> optionalNumber(const json& j, const char* key, const std::string& where) {
    if (!j.contains(key) || j[key].is_null())
        return std::nullopt;
    if (!j[key].is_number())
        bad(where, std::string("field '") + key + "' must be a number or null");
    return j[key].get<double>();
}

std::optional<std::uint64_t> optionalCount(const json& j, const char* key,
                                           const std::string& where) {
    if (!j.contains(key) || j[key].is_null())
        return std::nullopt;
    if (!j[key].is_number_unsigned())
        bad(where, std::string("field '") + key + "' must be a count or null");
    return j[key].get<std::uint64_t>();
}

FitStatus statusFrom(const json& j, const std::string& where) {
    const std::string s = j.is_string() ? j.get<std::string>() : std::string();
    for (FitStatus status :
         {FitStatus::Ok, FitStatus::Diverged, FitStatus::Refused, FitStatus::Failed})
        if (s == toString(status))
            return status;
    bad(where, "field 'status' must be ok, diverged, refused or failed, got " + j.dump());
}

std::vector<std::optional<double>> perOutputFrom(const json& j, const std::string& where) {
    std::vector<std::optional<double>> out;
    if (j.is_null())
        return out; // a diverged, refused or failed score writes none
    if (!j.is_array())
        bad(where, "field 'nrmse_per_output' must be a list or null");
    for (const json& v : j) {
        if (!v.is_null() && !v.is_number())
            bad(where, "field 'nrmse_per_output' holds " + v.dump());
        out.push_back(v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt);
    }
    return out;
}

} // namespace

PartSetScore partSetScoreFromJson(const json& j, const std::string& where) {
    if (!j.is_object())
        bad(where, "expected an object");
    try {
        PartSetScore s;
        s.horizon = j.value("horizon", 0);
        s.status = statusFrom(member(j, "status", where), where);
        s.nrmse = optionalNumber(j, "nrmse", where);
        s.perOutput = perOutputFrom(j.value("nrmse_per_output", json()), where);
        s.samples = member(j, "samples", where).get<Index>();
        for (const json& r : member(j, "per_run", where)) {
            const std::string at = where + ".per_run";
            RunScore run;
            run.name = member(r, "name", at).get<std::string>();
            run.status = statusFrom(member(r, "status", at), at);
            run.nrmse = optionalNumber(r, "nrmse", at);
            run.perOutput = perOutputFrom(r.value("nrmse_per_output", json()), at);
            run.samples = member(r, "samples", at).get<Index>();
            s.perRun.push_back(std::move(run));
        }
        s.warnings = j.value("warnings", std::vector<std::string>());
        return s;
    } catch (const json::exception& e) {
        bad(where, e.what());
    }
}

FitOutcome fitOutcomeFromJson(const json& j, const std::string& where) {
    if (!j.is_object())
        bad(where, "expected an object");
    FitOutcome o;
    try {
        // The config's own fields sit at the top level (FitOutcome::toJson starts from them).
        o.config = ModelConfig::fromJson(j, where);
        o.dims.basisDim = optionalCount(j, "basis_dim", where);
        o.dims.liftedDim = optionalCount(j, "lifted_dim", where);
        o.dims.regressorDim = optionalCount(j, "regressor_dim", where).value_or(0);
        if (j.contains("order") && !j["order"].is_null())
            o.dims.order = j["order"].get<int>();
        if (j.value("route", std::string()) == toString(FitRoute::Kernel))
            o.route = FitRoute::Kernel;
        const json& train = member(j, "train", where);
        const json& test = member(j, "test", where);
        o.train = partSetScoreFromJson(train, where + ".train");
        o.test = partSetScoreFromJson(test, where + ".test");
        if (train.contains("h_step"))
            o.trainAhead = partSetScoreFromJson(train["h_step"], where + ".train.h_step");
        if (test.contains("h_step"))
            o.testAhead = partSetScoreFromJson(test["h_step"], where + ".test.h_step");
        if (j.contains("validation"))
            o.validation = partSetScoreFromJson(j["validation"], where + ".validation");
        o.fitSeconds = member(j, "fit_seconds", where).get<double>();
        o.status = statusFrom(member(j, "status", where), where);
        o.reason = j.value("reason", std::string());
        const json& estimate = member(j, "estimate", where);
        o.estimate.bytes = member(estimate, "bytes", where + ".estimate").get<double>();
        o.estimate.flops = member(estimate, "flops", where + ".estimate").get<double>();
        o.estimate.breakdown = estimate.value("breakdown", std::string());
        o.rate.flopsPerSecond =
            member(estimate, "flops_per_second", where + ".estimate").get<double>();
        o.rate.source = estimate.value("rate_source", std::string());
        o.warnings = j.value("warnings", std::vector<std::string>());
        if (j.contains("health") && !j["health"].is_null())
            o.health = FitHealth::fromJson(j["health"]);
        // What a fitted model added (the SSM's "ssm" summary): every member toJson does not
        // write itself, kept as data.
        static const char* const known[] = {
            "model",  "delays",       "ridge",    "rollout",   "seed",       "model_params",
            "basis",  "basis_params", "degree",   "basis_dim", "lifted_dim", "regressor_dim",
            "order",  "route",        "train",    "test",      "validation", "fit_seconds",
            "status", "reason",       "estimate", "warnings",  "health"};
        for (const auto& [key, value] : j.items()) {
            bool isKnown = false;
            for (const char* k : known)
                isKnown = isKnown || key == k;
            if (!isKnown)
                o.modelSummary[key] = value;
        }
    } catch (const InputError&) {
        throw;
    } catch (const json::exception& e) {
        bad(where, e.what());
    }
    return o;
}

SweepRequest sweepRequestFromJson(const json& j, const std::string& where) {
    if (!j.is_object())
        bad(where, "expected an object");
    SweepRequest r;
    try {
        r.bases = member(j, "bases", where).get<std::vector<std::string>>();
        r.models = member(j, "models", where).get<std::vector<std::string>>();
        const json& degrees = member(j, "degrees", where);
        const json& delays = member(j, "delays", where);
        r.degreeFrom = degrees.at(0).get<int>();
        r.degreeTo = degrees.at(1).get<int>();
        r.delaysFrom = delays.at(0).get<int>();
        r.delaysTo = delays.at(1).get<int>();
        r.ridges = member(j, "ridges", where).get<std::vector<double>>();
        const json& baseline = member(j, "baseline", where);
        r.ssmBaseline = baseline.is_string();
        if (r.ssmBaseline)
            r.baselineModel = baseline.get<std::string>();
        r.validationFraction = member(j, "validation_fraction", where).get<double>();
        r.horizon = member(j, "horizon", where).get<int>();
        r.maxMemoryBytes = member(j, "max_memory_bytes", where).get<double>();
        r.jobs = member(j, "jobs", where).get<int>();
        r.common = ModelConfig::fromJson(member(j, "common", where), where + ".common");
    } catch (const InputError&) {
        throw;
    } catch (const json::exception& e) {
        bad(where, e.what());
    }
    return r;
}

} // namespace koopman
