#pragma once
/// @file StateSpaceModelFactory.h
/// @brief The ModelFactory of the state-space baseline (no basis; the order is known only
/// after N4SID when the user gave none). Qt-free; the ssm plugin instantiates it over its
/// plugin interface (koopman/plugin/StateSpaceModelPlugin.h).
#include "koopman/models/ModelFactory.h"
#include "koopman/models/StateSpaceModel.h"

#include <memory>
#include <optional>
#include <type_traits>

namespace koopman {

/// `Interface` is ModelFactory or an interface derived from it (the Qt plugin interface).
template <class Interface = ModelFactory> class StateSpaceModelFactory : public Interface {
    static_assert(std::is_base_of_v<ModelFactory, Interface>,
                  "StateSpaceModelFactory implements ModelFactory or an interface derived from it");

public:
    [[nodiscard]] bool needsBasis() const override { return false; }
    [[nodiscard]] int basisVariables(int, int, int) const override { return 0; }

    [[nodiscard]] ModelDimensions dimensions(const ModelConfig& config,
                                             const BasisFactory*) const override {
        return StateSpaceModel::dimensionsFor(config, std::nullopt);
    }

    [[nodiscard]] ResourceEstimate estimate(const ModelConfig& config, const ModelDimensions& dims,
                                            std::uint64_t trainingPairs,
                                            std::uint64_t evaluatedSamples) const override {
        ModelConfig sized = config;
        if (dims.order)
            sized.modelParams["order"] = *dims.order;
        return StateSpaceModel::estimateFor(sized, trainingPairs, evaluatedSamples);
    }

    [[nodiscard]] std::unique_ptr<Model> create(const ModelConfig& config,
                                                const BasisFactory*) const override {
        return std::make_unique<StateSpaceModel>(config);
    }

    [[nodiscard]] std::unique_ptr<Model> load(const nlohmann::json& saved,
                                              const BasisFactory*) const override {
        return std::make_unique<StateSpaceModel>(StateSpaceModel::fromJson(saved));
    }
};

} // namespace koopman
