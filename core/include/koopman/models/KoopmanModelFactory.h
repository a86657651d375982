#pragma once
/// @file KoopmanModelFactory.h
/// @brief The ModelFactory answers shared by the linear, bilinear and nonlinear Koopman
/// models. Qt-free; the Qt plugins instantiate it over their plugin interface
/// (koopman/plugin/KoopmanModelPlugin.h), tests and Qt-free hosts over ModelFactory itself.
#include "koopman/Error.h"
#include "koopman/models/KernelKoopmanModel.h"
#include "koopman/models/KoopmanNonlinearModel.h"
#include "koopman/models/LiftedKoopmanModel.h"
#include "koopman/models/ModelFactory.h"
#include "koopman/models/ModelSizing.h"

#include <memory>
#include <string>
#include <type_traits>

namespace koopman {

/// `Interface` is ModelFactory or an interface derived from it (the Qt plugin interface).
template <class Interface = ModelFactory> class KoopmanModelFactory : public Interface {
    static_assert(std::is_base_of_v<ModelFactory, Interface>,
                  "KoopmanModelFactory implements ModelFactory or an interface derived from it");

public:
    explicit KoopmanModelFactory(KoopmanKind kind) : kind_(kind) {}

    [[nodiscard]] bool needsBasis() const override { return true; }

    [[nodiscard]] int basisVariables(int n, int m, int d) const override {
        return koopmanBasisVariables(kind_, n, m, d);
    }

    [[nodiscard]] ModelDimensions dimensions(const ModelConfig& config,
                                             const BasisFactory* basis) const override {
        const BasisFactory& b = requireBasis(basis);
        const int p = basisVariables(config.outputs, config.inputs, config.delays);
        return koopmanDimensions(kind_, config, b.basisDimension(p, config.basisArguments()),
                                 b.containsLinearTerms());
    }

    [[nodiscard]] ResourceEstimate estimate(const ModelConfig& config, const ModelDimensions& dims,
                                            std::uint64_t trainingPairs,
                                            std::uint64_t evaluatedSamples) const override {
        return koopmanEstimate(kind_, config, dims, trainingPairs, evaluatedSamples);
    }

    [[nodiscard]] std::unique_ptr<Model> create(const ModelConfig& config,
                                                const BasisFactory* basis) const override {
        const int p = basisVariables(config.outputs, config.inputs, config.delays);
        std::shared_ptr<const Basis> built = requireBasis(basis).create(p, config.basisArguments());
        if (kind_ == KoopmanKind::Nonlinear)
            return std::make_unique<KoopmanNonlinearModel>(config, std::move(built));
        return std::make_unique<LiftedKoopmanModel>(kind_, config, std::move(built));
    }

    [[nodiscard]] std::optional<ResourceEstimate>
    kernelRouteEstimate(const ModelConfig& config, const BasisFactory* basis,
                        std::uint64_t trainingPairs, std::uint64_t evaluatedSamples) const override {
        const auto kernel = kernelOf(config, basis);
        if (!kernel)
            return std::nullopt;
        return koopmanKernelEstimate(kind_, config, kernel->flopsPerEntry(),
                                     static_cast<std::uint64_t>(kernel->preparedColumns()),
                                     trainingPairs, evaluatedSamples);
    }

    [[nodiscard]] std::unique_ptr<Model> createKernelRoute(const ModelConfig& config,
                                                           const BasisFactory* basis) const override {
        std::shared_ptr<const LiftedKernel> kernel = kernelOf(config, basis);
        if (!kernel)
            throw InputError(std::string("model '") + toString(kind_) + "' with basis '" +
                             config.basis + "' and rollout '" + toString(config.rollout) +
                             "' has no kernel route");
        return std::make_unique<KernelKoopmanModel>(kind_, config, std::move(kernel));
    }

    [[nodiscard]] std::unique_ptr<Model> load(const nlohmann::json& saved,
                                              const BasisFactory* basis) const override {
        if (!saved.is_object() || !saved.contains("basis"))
            throw InputError("saved model: missing field 'basis'");
        if (saved.contains("route") && saved["route"] == "kernel")
            return loadKernelRoute(saved, requireBasis(basis));
        std::shared_ptr<const Basis> built = requireBasis(basis).load(saved["basis"]);
        if (kind_ == KoopmanKind::Nonlinear)
            return KoopmanNonlinearModel::fromJson(saved, std::move(built));
        return LiftedKoopmanModel::fromJson(kind_, saved, std::move(built));
    }

private:
    /// The basis's closed-form kernel when this kind and rollout can use it, else null.
    std::unique_ptr<LiftedKernel> kernelOf(const ModelConfig& config,
                                           const BasisFactory* basis) const {
        if (!basis || !KernelKoopmanModel::supports(kind_, config.rollout))
            return nullptr;
        const int p = basisVariables(config.outputs, config.inputs, config.delays);
        return basis->createKernel(p, config.basisArguments());
    }

    std::unique_ptr<Model> loadKernelRoute(const nlohmann::json& saved,
                                           const BasisFactory& basis) const {
        const nlohmann::json& b = saved["basis"];
        if (!b.is_object() || !b.contains("variables") || !b["variables"].is_number_integer() ||
            !b.contains("parameters") || !b["parameters"].is_object())
            throw InputError("saved model: field 'basis' needs 'variables' and 'parameters'");
        std::shared_ptr<const LiftedKernel> kernel =
            basis.createKernel(b["variables"].get<int>(), b["parameters"]);
        if (!kernel)
            throw InputError("saved model: route 'kernel', but basis '" +
                             b.value("id", std::string("?")) + "' has no closed-form kernel");
        return KernelKoopmanModel::fromJson(kind_, saved, std::move(kernel));
    }

    const BasisFactory& requireBasis(const BasisFactory* basis) const {
        if (!basis)
            throw InputError(std::string("model '") + toString(kind_) + "' needs a basis");
        return *basis;
    }

    KoopmanKind kind_;
};

} // namespace koopman
