#pragma once
/// @file LiftedKoopmanModel.h
/// @brief The Koopman linear (KLM) and bilinear (KBM) models of METHOD.md §6:
/// z_{k+1} = A z_k (+ Σ_i u_{k,i} H_i z_k) + B u_k, ŷ_k = C z_k, z = ψ(ζ).
///
/// One class for both: they share the lifted state, the exact shift rows, the fit and the two
/// rollouts, and differ only in the bilinear columns of the regressor and of the step.
#include "koopman/lifting/LiftedState.h"
#include "koopman/models/Model.h"
#include "koopman/models/ModelSizing.h"
#include "koopman/prep/DelayEmbedding.h"

#include <memory>
#include <optional>
#include <vector>

namespace koopman {

class BatchStepper;

class LiftedKoopmanModel : public Model {
public:
    /// `kind` is Linear or Bilinear; `basis` has p = q = n(d+1) + m·d variables (config holds
    /// n, m, d). Throws InputError on a mismatch.
    LiftedKoopmanModel(KoopmanKind kind, ModelConfig config, std::shared_ptr<const Basis> basis);

    /// Rebuilds a fitted model from toJson(); `basis` is the saved basis rebuilt by its plugin.
    /// Throws InputError naming the field that is missing or has the wrong shape.
    [[nodiscard]] static std::unique_ptr<LiftedKoopmanModel>
    fromJson(KoopmanKind kind, const nlohmann::json& saved, std::shared_ptr<const Basis> basis);

    [[nodiscard]] std::string id() const override;
    [[nodiscard]] const ModelConfig& config() const override { return config_; }
    [[nodiscard]] ModelDimensions dimensions() const override;
    /// Fits the rows of [A B (H)] that are not known exactly; the shift rows and the constant
    /// are set (METHOD.md §6). Throws CancelledError when `cancel` is raised between blocks.
    void fit(const std::vector<Part>& scaledTrain, CancelFlag cancel = nullptr) override;
    [[nodiscard]] Trajectory simulate(const Part& scaledPart) const override;
    [[nodiscard]] Trajectory predictAhead(const Part& scaledPart, int horizon) const override;
    [[nodiscard]] nlohmann::json toJson() const override;
    [[nodiscard]] const RegressionDiagnostics* regressionDiagnostics() const override {
        return diagnostics_ ? &*diagnostics_ : nullptr;
    }

    [[nodiscard]] bool fitted() const { return fitted_; }
    [[nodiscard]] const Matrix& a() const { return a_; }             ///< N x N
    [[nodiscard]] const Matrix& b() const { return b_; }             ///< N x m
    [[nodiscard]] const std::vector<Matrix>& h() const { return h_; } ///< m of N x N (KBM only)
    [[nodiscard]] const Matrix& c() const { return c_; }             ///< n x N, [I_n 0]
    [[nodiscard]] const LiftedState& liftedState() const { return lifted_; }
    [[nodiscard]] const DelayEmbedding& embedding() const { return embedding_; }

private:
    void assemble(const Matrix& fittedRows);
    void setExactRows();
    void requireFitted() const;
    [[nodiscard]] std::unique_ptr<BatchStepper> makeStepper() const;

    KoopmanKind kind_;
    ModelConfig config_;
    DelayEmbedding embedding_;
    LiftedState lifted_;
    Matrix a_;
    Matrix b_;
    std::vector<Matrix> h_;
    Matrix c_;
    bool fitted_ = false;
    std::optional<RegressionDiagnostics> diagnostics_; ///< of the last fit()
};

} // namespace koopman
