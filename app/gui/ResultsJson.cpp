#include "gui/ResultsJson.h"

#include "koopman/Error.h"

namespace kw {

namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& field, const std::string& what) {
    throw koopman::InputError(field + ": " + what);
}

const json& member(const json& j, const char* key, const std::string& where) {
    if (!j.is_object() || !j.contains(key))
        bad(where + key, "missing");
    return j[key];
}

std::optional<double> optionalNumber(const json& j, const char* key, const std::string& where) {
    if (!j.contains(key) || j[key].is_null())
        return std::nullopt;
    if (!j[key].is_number())
        bad(where + key, "expected a number or null");
    return j[key].get<double>();
}

std::optional<std::uint64_t> optionalCount(const json& j, const char* key,
                                           const std::string& where) {
    if (!j.contains(key) || j[key].is_null())
        return std::nullopt;
    if (!j[key].is_number_unsigned())
        bad(where + key, "expected a count or null");
    return j[key].get<std::uint64_t>();
}

koopman::FitStatus statusFrom(const json& j, const std::string& field) {
    const std::string s = j.is_string() ? j.get<std::string>() : std::string();
    for (koopman::FitStatus status : {koopman::FitStatus::Ok, koopman::FitStatus::Diverged,
                                      koopman::FitStatus::Refused, koopman::FitStatus::Failed})
        if (s == koopman::toString(status))
            return status;
    bad(field, "expected ok, diverged, refused or failed, got " + j.dump());
}

std::vector<std::optional<double>> perOutputFrom(const json& j) {
    std::vector<std::optional<double>> out;
    if (j.is_array())
        for (const json& v : j)
            out.push_back(v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt);
    return out;
}

koopman::PartSetScore scoreFrom(const json& j, const std::string& where) {
    if (!j.is_object())
        bad(where, "expected an object");
    koopman::PartSetScore s;
    s.status = statusFrom(member(j, "status", where + "."), where + ".status");
    s.nrmse = optionalNumber(j, "nrmse", where + ".");
    s.perOutput = perOutputFrom(j.value("nrmse_per_output", json()));
    s.samples = j.value("samples", koopman::Index(0));
    s.horizon = j.value("horizon", 0);
    for (const json& r : j.value("per_run", json::array())) {
        koopman::RunScore run;
        run.name = r.value("name", std::string());
        run.status = statusFrom(r.value("status", json("ok")), where + ".per_run.status");
        run.nrmse = optionalNumber(r, "nrmse", where + ".per_run.");
        run.perOutput = perOutputFrom(r.value("nrmse_per_output", json()));
        run.samples = r.value("samples", koopman::Index(0));
        s.perRun.push_back(std::move(run));
    }
    s.warnings = j.value("warnings", std::vector<std::string>());
    return s;
}

// The config fields that FitOutcome::toJson writes at its top level.
void readConfigFields(const json& j, koopman::ModelConfig& c, const std::string& where) {
    (void)member(j, "model", where);
    // The one serialized form of a config (ModelConfig::fromJson), also for older results.
    c = koopman::ModelConfig::fromJson(j, where.empty() ? std::string("config")
                                                         : where.substr(0, where.size() - 1));
}

koopman::FitOutcome outcomeFrom(const json& j, const std::string& where) {
    if (!j.is_object())
        bad(where, "expected an object");
    const std::string in = where.empty() ? std::string() : where + ".";
    koopman::FitOutcome o;
    try {
        readConfigFields(j, o.config, in);
        o.dims.basisDim = optionalCount(j, "basis_dim", in);
        o.dims.liftedDim = optionalCount(j, "lifted_dim", in);
        o.dims.regressorDim = optionalCount(j, "regressor_dim", in).value_or(0);
        if (j.contains("order") && j["order"].is_number_integer())
            o.dims.order = j["order"].get<int>();
        o.train = scoreFrom(member(j, "train", in), in + "train");
        o.test = scoreFrom(member(j, "test", in), in + "test");
        if (j["train"].contains("h_step"))
            o.trainAhead = scoreFrom(j["train"]["h_step"], in + "train.h_step");
        if (j["test"].contains("h_step"))
            o.testAhead = scoreFrom(j["test"]["h_step"], in + "test.h_step");
        if (j.contains("validation") && j["validation"].is_object())
            o.validation = scoreFrom(j["validation"], in + "validation");
        o.fitSeconds = j.value("fit_seconds", 0.0);
        o.status = statusFrom(member(j, "status", in), in + "status");
        o.reason = j.value("reason", std::string());
        if (j.value("route", std::string()) == "kernel")
            o.route = koopman::FitRoute::Kernel;
        if (j.contains("estimate") && j["estimate"].is_object()) {
            o.estimate.bytes = j["estimate"].value("bytes", 0.0);
            o.estimate.flops = j["estimate"].value("flops", 0.0);
            o.estimate.breakdown = j["estimate"].value("breakdown", std::string());
            // Results saved before the rate was measured carry none: the nominal one.
            o.rate.flopsPerSecond =
                j["estimate"].value("flops_per_second", koopman::kNominalFlopsPerSecond);
            o.rate.source = j["estimate"].value("rate_source", std::string("nominal"));
        }
        o.warnings = j.value("warnings", std::vector<std::string>());
        if (j.contains("ssm") && j["ssm"].is_object())
            o.modelSummary = {{"ssm", j["ssm"]}}; // written back as it was read
        if (j.contains("health") && j["health"].is_object())
            o.health = koopman::FitHealth::fromJson(j["health"]);
    } catch (const nlohmann::json::exception& e) {
        bad(where.empty() ? std::string("fit") : where, e.what());
    }
    return o;
}

} // namespace

koopman::ModelConfig modelConfigFromJson(const json& j) {
    if (!j.is_object())
        bad("config", "expected an object");
    koopman::ModelConfig c;
    try {
        readConfigFields(j, c, "config.");
    } catch (const nlohmann::json::exception& e) {
        bad("config", e.what());
    }
    return c;
}

koopman::FitOutcome fitOutcomeFromJson(const json& j) {
    return outcomeFrom(j, std::string());
}

koopman::SweepResult sweepResultFromJson(const json& j) {
    koopman::SweepResult r;
    try {
        const json& q = member(j, "request", "sweep.");
        koopman::SweepRequest& req = r.request;
        req.bases = member(q, "bases", "sweep.request.").get<std::vector<std::string>>();
        req.models = member(q, "models", "sweep.request.").get<std::vector<std::string>>();
        const json& degrees = member(q, "degrees", "sweep.request.");
        const json& delays = member(q, "delays", "sweep.request.");
        req.degreeFrom = degrees.at(0).get<int>();
        req.degreeTo = degrees.at(1).get<int>();
        req.delaysFrom = delays.at(0).get<int>();
        req.delaysTo = delays.at(1).get<int>();
        req.ssmBaseline = q.contains("baseline") && q["baseline"].is_string();
        if (req.ssmBaseline)
            req.baselineModel = q["baseline"].get<std::string>();
        req.validationFraction = q.value("validation_fraction", req.validationFraction);
        req.horizon = q.value("horizon", req.horizon);
        req.maxMemoryBytes = q.value("max_memory_bytes", req.maxMemoryBytes);
        req.jobs = q.value("jobs", req.jobs);
        if (q.contains("common"))
            req.common = modelConfigFromJson(q["common"]);
        const json& results = member(j, "results", "sweep.");
        if (!results.is_array())
            bad("sweep.results", "expected an array");
        for (std::size_t i = 0; i < results.size(); ++i) {
            const json& c = results[i];
            const std::string where = "sweep.results[" + std::to_string(i) + "]";
            koopman::SweepCell cell;
            cell.outcome = outcomeFrom(c, where);
            cell.basis = cell.outcome.config.basis;
            cell.model = cell.outcome.config.model;
            cell.baseline = cell.basis.empty();
            cell.degree = cell.baseline ? 0 : cell.outcome.config.degree();
            cell.delays = cell.outcome.config.delays;
            cell.best = c.value("best", false);
            r.cells.push_back(std::move(cell));
        }
        r.cancelled = j.value("cancelled", false);
        r.seconds = j.value("seconds", 0.0);
    } catch (const nlohmann::json::exception& e) {
        bad("sweep", e.what());
    }
    return r;
}

} // namespace kw
