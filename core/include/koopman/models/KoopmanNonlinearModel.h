#pragma once
/// @file KoopmanNonlinearModel.h
/// @brief The Koopman nonlinear model (KNM) of METHOD.md §6: y_{k+1} = W ψ([ζ_k; u_k]), ζ_{k+1}
/// assembled from the predicted output, the shifted outputs of ζ_k and the inputs.
#include "koopman/lifting/LiftedState.h"
#include "koopman/models/Model.h"
#include "koopman/prep/DelayEmbedding.h"

#include <memory>
#include <optional>

namespace koopman {

class BatchStepper;

class KoopmanNonlinearModel : public Model {
public:
    /// `basis` has p = q + m variables (config holds n, m, d). Throws InputError on a mismatch.
    KoopmanNonlinearModel(ModelConfig config, std::shared_ptr<const Basis> basis);

    /// Rebuilds a fitted model from toJson(); `basis` is the saved basis rebuilt by its plugin.
    [[nodiscard]] static std::unique_ptr<KoopmanNonlinearModel>
    fromJson(const nlohmann::json& saved, std::shared_ptr<const Basis> basis);

    [[nodiscard]] std::string id() const override { return "nonlinear"; }
    [[nodiscard]] const ModelConfig& config() const override { return config_; }
    [[nodiscard]] ModelDimensions dimensions() const override;
    void fit(const std::vector<Part>& scaledTrain, CancelFlag cancel = nullptr) override;
    [[nodiscard]] Trajectory simulate(const Part& scaledPart) const override;
    [[nodiscard]] Trajectory predictAhead(const Part& scaledPart, int horizon) const override;
    [[nodiscard]] nlohmann::json toJson() const override;
    [[nodiscard]] const RegressionDiagnostics* regressionDiagnostics() const override {
        return diagnostics_ ? &*diagnostics_ : nullptr;
    }

    [[nodiscard]] bool fitted() const { return fitted_; }
    [[nodiscard]] const Matrix& w() const { return w_; } ///< n x N
    [[nodiscard]] const LiftedState& liftedState() const { return lifted_; }

private:
    void requireFitted() const;

    ModelConfig config_;
    DelayEmbedding embedding_;
    LiftedState lifted_;
    Matrix w_;
    bool fitted_ = false;
    std::optional<RegressionDiagnostics> diagnostics_; ///< of the last fit()
};

} // namespace koopman
