#pragma once
/// @file ModelFactory.h
/// @brief What the engine asks of a model kind: its sizes and cost without building it, and
/// the model itself. Plain C++ (no Qt); the Qt plugin interface (koopman/plugin/ModelPlugin.h)
/// is one way to hand one out.
#include "koopman/Error.h"
#include "koopman/lifting/BasisFactory.h"
#include "koopman/models/Model.h"
#include "koopman/models/ModelConfig.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>

namespace koopman {

class ModelFactory {
public:
    virtual ~ModelFactory() = default;

    /// False for models without a lifting (ssm).
    [[nodiscard]] virtual bool needsBasis() const = 0;
    /// p, the number of basis variables, for n outputs, m inputs and d delays
    /// (q for KLM and KBM, q + m for KNM; 0 when !needsBasis()).
    [[nodiscard]] virtual int basisVariables(int n, int m, int d) const = 0;

    /// Dimensions of a fit, computed without building anything. `basis` is null when
    /// !needsBasis().
    [[nodiscard]] virtual ModelDimensions dimensions(const ModelConfig& config,
                                                     const BasisFactory* basis) const = 0;
    /// Memory and work of fitting and evaluating on `trainingPairs` snapshot pairs and
    /// `evaluatedSamples` simulated samples (the guard's input).
    [[nodiscard]] virtual ResourceEstimate estimate(const ModelConfig& config,
                                                    const ModelDimensions& dims,
                                                    std::uint64_t trainingPairs,
                                                    std::uint64_t evaluatedSamples) const = 0;

    /// A model ready to fit. `basis` is null when !needsBasis(); the model builds its Basis
    /// through it with basisVariables(...) variables and config.basisArguments().
    [[nodiscard]] virtual std::unique_ptr<Model> create(const ModelConfig& config,
                                                        const BasisFactory* basis) const = 0;
    /// The kernel route (docs/kernel-route.md): the cost of fitting `config` through the
    /// basis's closed-form kernel instead of its features, or nullopt when the model or the
    /// basis has no such route. runFit takes it only where the feature route is refused.
    [[nodiscard]] virtual std::optional<ResourceEstimate>
    kernelRouteEstimate(const ModelConfig& /*config*/, const BasisFactory* /*basis*/,
                        std::uint64_t /*trainingPairs*/, std::uint64_t /*evaluatedSamples*/) const {
        return std::nullopt;
    }
    /// A model ready to fit by the kernel route; only where kernelRouteEstimate gives one.
    [[nodiscard]] virtual std::unique_ptr<Model> createKernelRoute(const ModelConfig& config,
                                                                   const BasisFactory* basis) const;

    /// Rebuilds a fitted model from Model::toJson() (`basis` rebuilds its basis).
    [[nodiscard]] virtual std::unique_ptr<Model> load(const nlohmann::json& saved,
                                                      const BasisFactory* basis) const = 0;
};

inline std::unique_ptr<Model> ModelFactory::createKernelRoute(const ModelConfig& config,
                                                             const BasisFactory* /*basis*/) const {
    throw InputError("model '" + config.model + "' has no kernel route");
}

} // namespace koopman
