// The state-space baseline plugin: a thin factory, the model (N4SID) lives in koopman_models.
#include "koopman/Error.h"
#include "koopman/models/StateSpaceModel.h"
#include "koopman/plugin/ModelPlugin.h"

#include <QObject>

#include <memory>

class SsmModelPlugin : public QObject, public koopman::ModelPlugin {
    Q_OBJECT
    Q_PLUGIN_METADATA(IID KOOPMAN_MODEL_PLUGIN_IID FILE "ssm.json")
    Q_INTERFACES(koopman::ModelPlugin)
public:
    [[nodiscard]] bool needsBasis() const override { return false; }
    [[nodiscard]] int basisVariables(int, int, int) const override { return 0; }

    [[nodiscard]] koopman::ModelDimensions dimensions(const koopman::ModelConfig& config,
                                                      const koopman::BasisPlugin*) const override {
        return koopman::StateSpaceModel::dimensionsFor(config, std::nullopt);
    }

    [[nodiscard]] koopman::ResourceEstimate
    estimate(const koopman::ModelConfig& config, const koopman::ModelDimensions& dims,
             std::uint64_t trainingPairs, std::uint64_t evaluatedSamples) const override {
        koopman::ModelConfig sized = config;
        if (dims.order)
            sized.modelParams["order"] = *dims.order;
        return koopman::StateSpaceModel::estimateFor(sized, trainingPairs, evaluatedSamples);
    }

    [[nodiscard]] std::unique_ptr<koopman::Model>
    create(const koopman::ModelConfig& config, const koopman::BasisPlugin*) const override {
        return std::make_unique<koopman::StateSpaceModel>(config);
    }

    [[nodiscard]] std::unique_ptr<koopman::Model> load(const nlohmann::json& saved,
                                                       const koopman::BasisPlugin*) const override {
        return std::make_unique<koopman::StateSpaceModel>(
            koopman::StateSpaceModel::fromJson(saved));
    }
};

#include "SsmModelPlugin.moc"
