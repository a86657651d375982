#include "koopman/evaluation/FitRunner.h"

#include "PreparedFit.h"

#include "koopman/Error.h"
#include "koopman/evaluation/FitGuard.h"
#include "koopman/evaluation/FitStatusOf.h"
#include "koopman/evaluation/MemoryBudget.h"
#include "koopman/lifting/Dimensions.h"
#include "koopman/models/FitProgress.h"
#include "koopman/models/StateSpaceModel.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

namespace koopman {

namespace {

/// What a request must hold whatever the plugins: the plugins' schemas bound it further.
void checkRequest(const FitRequest& request) {
    const ModelConfig& c = request.config;
    if (c.delays < 0)
        throw InputError("delays (d): expected an integer >= 0, got " + std::to_string(c.delays));
    if (!(c.ridge >= 0.0) || !std::isfinite(c.ridge))
        throw InputError("ridge (λ): expected a number >= 0, got " + std::to_string(c.ridge));
    if (request.horizon < 0)
        throw InputError("horizon: expected an integer >= 0, got " +
                         std::to_string(request.horizon));
    if (!(request.validationFraction >= 0.0 && request.validationFraction < 1.0))
        throw InputError("validation fraction: expected a number in [0, 1), got " +
                         std::to_string(request.validationFraction));
    if (request.part == FitPart::ValidationOnly && !(request.validationFraction > 0.0))
        throw InputError("a hold-out fit alone needs a validation fraction above 0");
    if (request.maxMemoryBytes < 0.0)
        throw InputError("memory limit: expected a positive number of bytes");
    if (!(request.maxSeconds >= 0.0))
        throw InputError("time limit: expected a number of seconds >= 0");
}

std::vector<Part> scaled(const Scaling& scaling, const std::vector<Part>& parts) {
    std::vector<Part> out;
    out.reserve(parts.size());
    for (const Part& p : parts)
        out.push_back(scaling.scalePart(p));
    return out;
}

Part slice(const Part& part, Index first, Index count) {
    Part s;
    s.run = part.run;
    s.role = part.role;
    s.firstRow = part.firstRow + first;
    s.t = part.t.segment(first, count);
    s.u = part.u.middleRows(first, count);
    s.y = part.y.middleRows(first, count);
    return s;
}

/// Algorithm 1's hold-out (METHOD.md §8): the last fraction F of every training part is
/// scored, the rest fitted. Both pieces keep at least d + 2 rows (one snapshot pair, one
/// scored sample); a part too short for that is fitted whole and not scored.
struct ValidationSplit {
    std::vector<Part> fit;
    std::vector<Part> holdout;
};

ValidationSplit splitForValidation(const std::vector<Part>& train, double fraction, int delays) {
    ValidationSplit split;
    const Index minimum = delays + 2;
    for (const Part& part : train) {
        const Index k = part.samples();
        Index held = static_cast<Index>(std::llround(fraction * static_cast<double>(k)));
        held = std::min(held, k - minimum);
        if (held < minimum) {
            split.fit.push_back(part);
            continue;
        }
        split.fit.push_back(slice(part, 0, k - held));
        split.holdout.push_back(slice(part, k - held, held));
    }
    return split;
}

void prefixWarnings(std::vector<std::string>& into, const std::string& prefix,
                    const std::vector<std::string>& warnings) {
    for (const std::string& w : warnings)
        into.push_back(prefix + w);
}

std::unique_ptr<Model> createModel(const ModelFactory& factory, const ModelConfig& config,
                                   const BasisFactory* basis, FitRoute route) {
    return route == FitRoute::Kernel ? factory.createKernelRoute(config, basis)
                                     : factory.create(config, basis);
}

/// Fits a fresh model on `fitParts` and scores its free run on `holdout` (Algorithm 1), with
/// the scaling of the fitted pieces alone: they are the training data of that fit.
PartSetScore validate(const Session& session, const ModelConfig& config, FitRoute route,
                      const ModelFactory& modelFactory, const BasisFactory* basisFactory,
                      const ValidationSplit& split, CancelFlag cancel) {
    PartSetScore score;
    if (split.holdout.empty()) {
        score.status = FitStatus::Failed;
        score.warnings.push_back("no training part is long enough to hold out a validation piece");
        return score;
    }
    try {
        const Scaling scaling = Scaling::fromParts(split.fit, session.inputs, session.outputs);
        std::unique_ptr<Model> model = createModel(modelFactory, config, basisFactory, route);
        {
            const FitProgressStage stage("validation fit");
            model->fit(scaled(scaling, split.fit), cancel);
        }
        const FitProgressStage stage("validation scoring");
        return scoreFreeRun(*model, scaled(scaling, split.holdout));
    } catch (...) {
        std::string reason;
        score.status = statusOf(std::current_exception(), reason, cancel);
        score.warnings.push_back("validation fit: " + reason);
    }
    return score;
}

PartSetScore notScored(FitStatus status) {
    PartSetScore s;
    s.status = status;
    return s;
}

} // namespace

FitOutcome runFit(const Session& session, const FitRequest& request, const PluginLookup& plugins,
                  MemoryBudget* budget, CancelFlag cancel) {
    checkRequest(request);
    FitOutcome out;
    const detail::PreparedFit prepared =
        detail::prepareFit(request.config, session.inputCount(), session.outputCount(), plugins);
    out.config = prepared.config;
    const ModelFactory& modelFactory = *prepared.model;
    const BasisFactory* basisFactory = prepared.basis;

    const std::vector<Part> trainParts = partsOf(session, PartRole::Train);
    const std::vector<Part> testParts = partsOf(session, PartRole::Test);
    out.scaling = Scaling::fromParts(trainParts, session.inputs, session.outputs);
    const std::vector<Part> scaledTrain = scaled(out.scaling, trainParts);
    const std::vector<Part> scaledTest = scaled(out.scaling, testParts);
    if (testParts.empty())
        out.warnings.push_back("the session has no test samples: only the training fit is scored");

    // The guard (FitGuard.h): the same verdict the GUI shows for this setup. A shared budget
    // when given (parallel sweep cells), else one of our own to reserve from.
    std::optional<MemoryBudget> ownBudget;
    MemoryBudget* guard = budget;
    if (!guard) {
        if (request.maxMemoryBytes > 0.0)
            ownBudget.emplace(request.maxMemoryBytes, "the memory limit");
        else
            ownBudget.emplace(MemoryBudget::systemDefaultBytes(), "70% of MemAvailable");
        guard = &*ownBudget;
    }
    FitRequest assessed = request;
    assessed.config = out.config;
    const GuardVerdict verdict = assessFit(fitSizes(session, assessed), assessed, plugins, guard);
    out.dims = verdict.dims;
    out.estimate = verdict.estimate;
    out.rate = request.rate;
    out.route = verdict.route;
    if (verdict.refused()) {
        out.status = FitStatus::Refused;
        out.reason = verdict.reason;
        out.train = notScored(FitStatus::Refused);
        out.test = notScored(FitStatus::Refused);
        return out;
    }

    MemoryBudget::Reservation held;
    try {
        held = guard->reserve(out.estimate.bytes, cancel);
    } catch (...) { // refused, or cancelled while waiting
        out.status = statusOf(std::current_exception(), out.reason, cancel);
        out.train = notScored(out.status);
        out.test = notScored(out.status);
        return out;
    }

    if (request.part == FitPart::ValidationOnly) {
        out.validation = validate(
            session, out.config, out.route, modelFactory, basisFactory,
            splitForValidation(trainParts, request.validationFraction, out.config.delays), cancel);
        out.train = notScored(out.validation->status);
        out.test = notScored(out.validation->status);
        return out;
    }

    try {
        std::shared_ptr<Model> model =
            createModel(modelFactory, out.config, basisFactory, out.route);
        const auto start = std::chrono::steady_clock::now();
        {
            const FitProgressStage stage("fit");
            model->fit(scaledTrain, cancel);
        }
        out.fitSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        // The SSM's order (and what follows from it) is known only now; a model that does
        // not report its sizes keeps the plugin's.
        const koopman::ModelDimensions fitted = model->dimensions();
        if (fitted.regressorDim > 0)
            out.dims = fitted;
        else if (fitted.order)
            out.dims.order = fitted.order;
        const FitProgressStage scoring("scoring");
        out.train = scoreFreeRun(*model, scaledTrain);
        out.test = scoreFreeRun(*model, scaledTest);
        if (request.horizon > 0) {
            out.trainAhead = scoreAhead(*model, scaledTrain, request.horizon);
            out.testAhead = scoreAhead(*model, scaledTest, request.horizon);
        }
        // The SSM's subspace step in words (docs/ssm.md): its singular values and chosen
        // order, stored as data so that results read back without a model keep it.
        if (const auto* ssm = dynamic_cast<const StateSpaceModel*>(model.get()))
            out.modelSummary = ssm->fitSummary();
        out.health = assessFitHealth(*model, session, scaledTest, out.train, out.test);
        out.model = std::move(model);
    } catch (...) {
        out.status = statusOf(std::current_exception(), out.reason, cancel);
        out.train = notScored(out.status);
        out.test = notScored(out.status);
        out.trainAhead.reset();
        out.testAhead.reset();
        out.health.reset();
        return out;
    }

    if (request.validationFraction > 0.0 && request.part == FitPart::Both)
        out.validation = validate(
            session, out.config, out.route, modelFactory, basisFactory,
            splitForValidation(trainParts, request.validationFraction, out.config.delays), cancel);

    prefixWarnings(out.warnings, "train: ", out.train.warnings);
    prefixWarnings(out.warnings, "test: ", out.test.warnings);
    if (out.train.status == FitStatus::Diverged || out.test.status == FitStatus::Diverged)
        out.status = FitStatus::Diverged;
    return out;
}

void mergeValidation(FitOutcome& refit, const FitOutcome& validationOnly) {
    // A Both run reaches the hold-out fit only when the refit ended Ok or Diverged.
    const bool reached = refit.status == FitStatus::Ok || refit.status == FitStatus::Diverged;
    refit.validation = reached ? validationOnly.validation : std::nullopt;
}

const char* toString(FitRoute route) {
    return route == FitRoute::Kernel ? "kernel" : "features";
}

namespace {

nlohmann::json dimensionJson(const std::optional<std::uint64_t>& v) {
    if (!v || *v == dims::saturated)
        return nullptr;
    return *v;
}

} // namespace

nlohmann::json FitOutcome::toJson() const {
    // The config's own fields (ModelConfig::toJson), then the sizes and scores of the fit.
    nlohmann::json j = config.toJson();
    const bool lifted = !config.basis.empty();
    j["basis"] = lifted ? nlohmann::json(config.basis) : nlohmann::json(nullptr);
    j["degree"] = lifted ? nlohmann::json(config.degree()) : nlohmann::json(nullptr);
    j["basis_dim"] = dimensionJson(dims.basisDim);
    j["lifted_dim"] = dimensionJson(dims.liftedDim);
    j["regressor_dim"] =
        dims.regressorDim == 0 ? nlohmann::json(nullptr) : dimensionJson(dims.regressorDim);
    if (dims.order)
        j["order"] = *dims.order;
    if (lifted)
        j["route"] = toString(route);
    j["train"] = koopman::toJson(train);
    if (trainAhead)
        j["train"]["h_step"] = koopman::toJson(*trainAhead);
    j["test"] = koopman::toJson(test);
    if (testAhead)
        j["test"]["h_step"] = koopman::toJson(*testAhead);
    if (validation)
        j["validation"] = koopman::toJson(*validation);
    j["fit_seconds"] = fitSeconds;
    j["status"] = toString(status);
    if (!reason.empty())
        j["reason"] = reason;
    j["estimate"] = {{"bytes", estimate.bytes},
                     {"flops", estimate.flops},
                     {"seconds", estimatedSeconds(estimate.flops, rate.flopsPerSecond)},
                     {"flops_per_second", rate.flopsPerSecond},
                     {"rate_source", rate.source},
                     {"breakdown", estimate.breakdown}};
    if (!warnings.empty())
        j["warnings"] = warnings;
    if (modelSummary.is_object())
        j.update(modelSummary);
    j["health"] = health ? health->toJson() : nlohmann::json(nullptr);
    return j;
}

} // namespace koopman
