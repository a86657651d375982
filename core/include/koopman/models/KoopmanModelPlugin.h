#pragma once
/// @file KoopmanModelPlugin.h
/// @brief The ModelPlugin answers shared by the linear, bilinear and nonlinear plugins, so that
/// each plugin is only its QObject factory and its metadata. For plugins only: it includes the
/// Qt plugin interface (koopman_plugin_api), which the Qt-free core library never does.
#include "koopman/Error.h"
#include "koopman/models/KoopmanNonlinearModel.h"
#include "koopman/models/LiftedKoopmanModel.h"
#include "koopman/models/ModelSizing.h"
#include "koopman/plugin/ModelPlugin.h"

#include <memory>
#include <string>

namespace koopman {

class KoopmanModelPlugin : public ModelPlugin {
public:
    explicit KoopmanModelPlugin(KoopmanKind kind) : kind_(kind) {}

    [[nodiscard]] bool needsBasis() const override { return true; }

    [[nodiscard]] int basisVariables(int n, int m, int d) const override {
        return koopmanBasisVariables(kind_, n, m, d);
    }

    [[nodiscard]] ModelDimensions dimensions(const ModelConfig& config,
                                             const BasisPlugin* basis) const override {
        const BasisPlugin& b = requireBasis(basis);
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
                                                const BasisPlugin* basis) const override {
        const int p = basisVariables(config.outputs, config.inputs, config.delays);
        std::shared_ptr<const Basis> built = requireBasis(basis).create(p, config.basisArguments());
        if (kind_ == KoopmanKind::Nonlinear)
            return std::make_unique<KoopmanNonlinearModel>(config, std::move(built));
        return std::make_unique<LiftedKoopmanModel>(kind_, config, std::move(built));
    }

    [[nodiscard]] std::unique_ptr<Model> load(const nlohmann::json& saved,
                                              const BasisPlugin* basis) const override {
        if (!saved.is_object() || !saved.contains("basis"))
            throw InputError("saved model: missing field 'basis'");
        std::shared_ptr<const Basis> built = requireBasis(basis).load(saved["basis"]);
        if (kind_ == KoopmanKind::Nonlinear)
            return KoopmanNonlinearModel::fromJson(saved, std::move(built));
        return LiftedKoopmanModel::fromJson(kind_, saved, std::move(built));
    }

private:
    const BasisPlugin& requireBasis(const BasisPlugin* basis) const {
        if (!basis)
            throw InputError(std::string("model '") + toString(kind_) + "' needs a basis");
        return *basis;
    }

    KoopmanKind kind_;
};

} // namespace koopman
