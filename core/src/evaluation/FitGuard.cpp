#include "koopman/evaluation/FitGuard.h"

#include "PreparedFit.h"

#include "koopman/Error.h"
#include "koopman/data/Part.h"
#include "koopman/evaluation/MemoryBudget.h"
#include "koopman/lifting/Dimensions.h"

#include <cstdio>
#include <optional>

namespace koopman {

namespace {

std::string dimension(std::uint64_t v) {
    return v == dims::saturated ? std::string("more than 1.8e19") : std::to_string(v);
}

/// The sizes behind a refusal, in the words of the `fit` JSON.
std::string dimensionsText(const ModelDimensions& d) {
    std::string text;
    if (d.basisDim)
        text += "basis_dim " + dimension(*d.basisDim) + ", ";
    if (d.liftedDim)
        text += "lifted_dim " + dimension(*d.liftedDim) + ", ";
    text += "regressor_dim " + dimension(d.regressorDim);
    return text;
}

std::string timeRefusal(const GuardVerdict& v, const MachineRate& rate, double maxSeconds) {
    const char* whose = rate.source == "nominal"              ? "the nominal"
                        : rate.source == "KOOPMAN_FLOPS_RATE" ? "KOOPMAN_FLOPS_RATE's"
                                                              : "this machine's measured";
    // Durations in the units a person reads ("about 6 h", "10 min"), never "2.06e+07 s".
    std::string limit = durationInWords(maxSeconds);
    if (maxSeconds < 1.0) {
        char small[32];
        std::snprintf(small, sizeof small, "%.2g s", maxSeconds);
        limit = small;
    } else if (limit.rfind("about ", 0) == 0) {
        limit.erase(0, 6); // a limit is exact: "10 min", not "about 10 min"
    }
    char text[320];
    std::snprintf(text, sizeof text,
                  "fit needs about %.3g floating-point operations, %s at %s "
                  "%.3g GFLOP/s, over the time limit of %s",
                  v.estimate.flops, durationInWords(v.seconds).c_str(), whose,
                  rate.flopsPerSecond / 1e9, limit.c_str());
    return std::string(text) + " (" + dimensionsText(v.dims) +
           "); use a smaller degree or a sparser basis (sparse-fourier), or raise the time limit";
}

} // namespace

FitSizes fitSizes(const Session& session, const FitRequest& request) {
    FitSizes sizes;
    sizes.inputs = session.inputCount();
    sizes.outputs = session.outputCount();
    const int d = request.config.delays;
    std::uint64_t samples = 0;
    for (const Index k : partLengths(session, PartRole::Train)) {
        if (k > d + 1)
            sizes.trainingPairs += static_cast<std::uint64_t>(k - d - 1);
        samples += static_cast<std::uint64_t>(k);
    }
    for (const Index k : partLengths(session, PartRole::Test))
        samples += static_cast<std::uint64_t>(k);
    if (sizes.trainingPairs == 0)
        throw InputError("session '" + session.name + "': no training part has more than " +
                         std::to_string(d + 1) + " samples, so there is no snapshot pair for " +
                         std::to_string(d) + " delays");
    sizes.evaluatedSamples = samples * static_cast<std::uint64_t>(1 + request.horizon);
    return sizes;
}

namespace {

/// The memory and time verdict on one route's estimate.
GuardVerdict judge(const FitRequest& request, const MemoryBudget* budget,
                   const ModelDimensions& dims, const ResourceEstimate& estimate) {
    GuardVerdict v;
    v.dims = dims;
    v.estimate = estimate;
    v.seconds = estimatedSeconds(v.estimate.flops, request.rate.flopsPerSecond);

    // Memory: a shared budget when given (parallel sweep cells), else the request's own limit
    // or what the machine has. A fit over the request's own limit is refused even when the
    // shared budget is larger.
    std::optional<MemoryBudget> own;
    if (!budget) {
        if (request.maxMemoryBytes > 0.0)
            own.emplace(request.maxMemoryBytes, "the memory limit");
        else
            own.emplace(MemoryBudget::systemDefaultBytes(), "70% of MemAvailable");
        budget = &*own;
    }
    v.availableBytes = budget->total();
    const bool overRequestCap =
        request.maxMemoryBytes > 0.0 && v.estimate.bytes > request.maxMemoryBytes;
    if (!budget->canEverFit(v.estimate.bytes) || overRequestCap) {
        v.decision = GuardDecision::RefusedMemory;
        if (overRequestCap && budget->canEverFit(v.estimate.bytes)) {
            v.availableBytes = request.maxMemoryBytes;
            v.reason = MemoryBudget(request.maxMemoryBytes, "the memory limit")
                           .refusalMessage(v.estimate, dimensionsText(v.dims));
        } else {
            v.reason = budget->refusalMessage(v.estimate, dimensionsText(v.dims));
        }
        return v;
    }

    // Time: a fit that fits in memory can still run for hours (the K x K form of a wide
    // basis is an eigen-decomposition of a K x K matrix). Refuse it with the numbers.
    if (request.maxSeconds > 0.0 && v.seconds > request.maxSeconds) {
        v.decision = GuardDecision::RefusedTime;
        v.reason = timeRefusal(v, request.rate, request.maxSeconds);
    }
    return v;
}

} // namespace

GuardVerdict assessFit(const FitSizes& sizes, const FitRequest& request,
                       const PluginLookup& plugins, const MemoryBudget* budget) {
    const detail::PreparedFit fit =
        detail::prepareFit(request.config, sizes.inputs, sizes.outputs, plugins);
    const ModelDimensions dims = fit.model->dimensions(fit.config, fit.basis);
    GuardVerdict v =
        judge(request, budget, dims,
              fit.model->estimate(fit.config, dims, sizes.trainingPairs, sizes.evaluatedSamples));
    if (!v.refused())
        return v;
    // The kernel route (docs/kernel-route.md) only where the feature route is refused, so
    // that every fit the features can do keeps its numbers.
    const auto kernel = fit.model->kernelRouteEstimate(fit.config, fit.basis, sizes.trainingPairs,
                                                       sizes.evaluatedSamples);
    if (!kernel)
        return v;
    GuardVerdict k = judge(request, budget, dims, *kernel);
    if (k.refused()) {
        v.reason += "; the kernel route is refused too: " + k.reason;
        return v;
    }
    k.route = FitRoute::Kernel;
    return k;
}

GuardVerdict assessFit(const Session& session, const FitRequest& request,
                       const PluginLookup& plugins, const MemoryBudget* budget) {
    return assessFit(fitSizes(session, request), request, plugins, budget);
}

} // namespace koopman
