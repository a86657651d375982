#pragma once
/// @file FitGuard.h
/// @brief The memory and time guard of a fit as one function: what runFit decides before it
/// fits, and what the GUI shows as "would be refused" for the current setup.
#include "koopman/data/Session.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/models/ModelConfig.h"

#include <cstdint>
#include <string>

namespace koopman {

class MemoryBudget;

/// @brief The sizes of the data a fit's estimate depends on.
struct FitSizes {
    int inputs = 0;                     ///< m
    int outputs = 0;                    ///< n
    std::uint64_t trainingPairs = 0;    ///< snapshot pairs of the training parts for d delays
    std::uint64_t evaluatedSamples = 0; ///< samples simulated: (train + test) · (1 + horizon)
};

/// The sizes runFit works with: every training part of K samples gives max(K − d − 1, 0)
/// snapshot pairs (METHOD.md §5), parts cut exactly as partsOf does.
[[nodiscard]] FitSizes fitSizes(const Session& session, const FitRequest& request);

enum class GuardDecision {
    Fit,           ///< go ahead (a fit sharing a budget may still wait for memory)
    RefusedMemory, ///< the estimate exceeds the memory that can ever be reserved
    RefusedTime,   ///< the estimated work exceeds the time limit at the request's rate
};

/// @brief What the guard says about one fit, with the numbers behind it.
struct GuardVerdict {
    GuardDecision decision = GuardDecision::Fit;
    ModelDimensions dims;
    ResourceEstimate estimate;
    double seconds = 0.0;        ///< estimate.flops at the request's rate
    double availableBytes = 0.0; ///< the memory the fit is measured against
    FitRoute route = FitRoute::Features; ///< Kernel where only the kernel route is allowed
    std::string reason;          ///< the one-line refusal; empty for Fit

    [[nodiscard]] bool refused() const { return decision != GuardDecision::Fit; }
};

/// The guard of runFit for `request` on data of `sizes`: the feature route, or where that is
/// refused and the model and basis have one, the kernel route (docs/kernel-route.md) (request.config.inputs/outputs are
/// taken from `sizes`). `budget` is the shared budget runFit would be given (null: the
/// request's memory limit, else kDefaultMemoryFraction of what the machine has). Throws
/// InputError for an unknown plugin id or a parameter a plugin rejects.
[[nodiscard]] GuardVerdict assessFit(const FitSizes& sizes, const FitRequest& request,
                                     const PluginLookup& plugins,
                                     const MemoryBudget* budget = nullptr);

/// The same for a session: fitSizes then assessFit.
[[nodiscard]] GuardVerdict assessFit(const Session& session, const FitRequest& request,
                                     const PluginLookup& plugins,
                                     const MemoryBudget* budget = nullptr);

} // namespace koopman
