#pragma once
#include "koopman/data/Session.h"
#include "koopman/evaluation/FitHealth.h"
#include "koopman/evaluation/MachineRate.h"
#include "koopman/evaluation/Score.h"
#include "koopman/lifting/BasisFactory.h"
#include "koopman/models/Model.h"
#include "koopman/models/ModelFactory.h"
#include "koopman/prep/Scaling.h"
#include "koopman/schema/PluginMetadata.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace koopman {

class MemoryBudget;

/// @brief Finds basis and model factories by id; the app fills it from its PluginRegistry
/// (the loaded Qt plugins, handed out as plain factories), tests from the core's own
/// factories. Returns null for an unknown id.
struct PluginLookup {
    std::function<const BasisFactory*(const std::string&)> basis;
    std::function<const ModelFactory*(const std::string&)> model;
    /// Optional: the ids known for a kind ("basis" or "model"), so that an unknown id's
    /// error can list them. May be left empty.
    std::function<std::vector<std::string>(const std::string& kind)> ids;
    /// Optional: the parsed metadata of a plugin (kind "basis" or "model"), null when
    /// unknown. When given, runFit validates every parameter against the schema.
    std::function<const PluginMetadata*(const std::string& kind, const std::string& id)> metadata;
};

/// @brief How a fit computes its least squares: through the lifted features (METHOD.md §6's
/// N x N or K x K form built from R), or through the basis's closed-form kernel where the
/// feature route is refused (docs/kernel-route.md).
enum class FitRoute { Features, Kernel };

/// "features", "kernel".
[[nodiscard]] const char* toString(FitRoute route);

/// @brief One fit, as `koopman-cli fit` asks for it.
/// Which of a fit's two fits runFit does (METHOD.md §8): both (the default: the fit on all
/// training data, then the hold-out fit when validationFraction > 0), or one of them, so that
/// a sweep can run a wide cell's two fits at once on two cores. Each part is guarded and
/// reserves its memory on its own.
enum class FitPart { Both, RefitOnly, ValidationOnly };

struct FitRequest {
    ModelConfig config;          ///< inputs/outputs are filled from the session
    int horizon = 0;             ///< h-step-ahead NRMSE as well when > 0
    double maxMemoryBytes = 0.0; ///< 0: what the machine has available
    /// The time guard: a fit whose estimated work takes longer than this at `rate` is
    /// refused; 0 (the default): no limit, a fit the user asked for runs, with progress.
    double maxSeconds = 0.0;
    /// The rate that turns the estimated work into seconds: the host's measured rate
    /// (machineRate) where it measured one, else the nominal 2 GFLOP/s.
    MachineRate rate;
    double validationFraction = 0.0; ///< > 0: fit on the first 1−F of each training part and
                                     ///< score the last F (METHOD.md §8) into `validation`
    /// ValidationOnly: only the hold-out fit, into `validation` (train and test not scored,
    /// no model); RefitOnly: everything but it. mergeValidation joins the two.
    FitPart part = FitPart::Both;
};

struct FitOutcome;
/// Gives `refit` (a RefitOnly outcome) the hold-out score of `validationOnly`, as one Both
/// run would have: only when the refit itself got as far as the hold-out fit (it was not
/// refused and did not fail), with its `validation` left empty otherwise.
void mergeValidation(FitOutcome& refit, const FitOutcome& validationOnly);

/// @brief Everything a fit produced: the `fit` JSON object of CONTRACT.md, plus the model.
struct FitOutcome {
    ModelConfig config;
    ModelDimensions dims;
    FitRoute route = FitRoute::Features; ///< the guard's choice (FitGuard.h)
    FitStatus status = FitStatus::Ok;    ///< Refused / Failed with `reason`; else the test status
    std::string reason;
    PartSetScore train;
    PartSetScore test;
    std::optional<PartSetScore> trainAhead;
    std::optional<PartSetScore> testAhead;
    std::optional<PartSetScore> validation;
    ResourceEstimate estimate;
    MachineRate rate; ///< the rate estimate.seconds was computed at
    double fitSeconds = 0.0;
    std::shared_ptr<Model> model; ///< null when refused or failed
    Scaling scaling;
    std::vector<std::string> warnings;
    /// Extra fields of the `fit` JSON that only a fitted model knows (the SSM's
    /// `ssm: {singular_values, order, order_rule}`), kept as data so that an outcome read back
    /// from saved results (no model) writes the same JSON. Empty object when there are none.
    nlohmann::json modelSummary = nlohmann::json::object();
    /// The numerical health of the fit (docs/health.md); null when refused or failed (no
    /// model was fitted: `reason` says why).
    std::optional<FitHealth> health;

    [[nodiscard]] nlohmann::json toJson() const;
};

/// Scales the session (training extremes), cuts it into parts, checks the memory guard,
/// fits, and scores the free run on training and test parts. Never throws for a bad fit:
/// refusals and failures come back as the outcome's status and reason, whatever the model
/// threw mapped by statusOf (FitStatusOf.h). Throws InputError for an unknown plugin id or a
/// session that cannot be scaled (and lets through what the factory's sizing throws).
[[nodiscard]] FitOutcome runFit(const Session& session, const FitRequest& request,
                                const PluginLookup& plugins, MemoryBudget* budget = nullptr,
                                CancelFlag cancel = nullptr);

/// A saved model (CONTRACT.md MODEL.json): the model's own JSON plus format, version,
/// scaling, channel names and the NRMSE it scored.
/// `workbenchVersion` is recorded as "workbench" (the app passes its KW_VERSION). Throws
/// InputError when the outcome holds no model (refused or failed).
[[nodiscard]] nlohmann::json savedModelJson(const FitOutcome& outcome, const Session& session,
                                            const std::string& workbenchVersion = {});

} // namespace koopman
