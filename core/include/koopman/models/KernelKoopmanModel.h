#pragma once
/// @file KernelKoopmanModel.h
/// @brief A Koopman model fitted by the kernel route (docs/kernel-route.md): the minimum-norm
/// (or ridge) solution of METHOD.md §6 for the rows of the model that predict the outputs,
/// ŷ_{k+1} = W r(ζ_k, u_k), held as W = Xᵀ R — the K training points and the K x n weights
/// X = (R Rᵀ)⁺ T — so that R Rᵀ and every prediction W r = Xᵀ (R r) come from the basis's
/// closed-form kernel (LiftedKernel.h) and no feature is ever formed. The regressors:
///
/// - KNM: r = ψ([ζ; u]), κ = k([ζ; u], [ζ'; u']);
/// - KLM (relifted rollout only): r = [ψ(ζ); u], κ = k(ζ, ζ') + uᵀu';
/// - KBM (relifted rollout only): r = [ψ(ζ); u_1 ψ̄(ζ); …; u_m ψ̄(ζ); u], κ = k(ζ, ζ')(1 + uᵀu'),
///   since ψ̄·ψ̄' = ψ·ψ' − 1.
///
/// The `lifted` rollout of KLM and KBM needs every row of A, which this route never forms.
#include "koopman/lifting/LiftedKernel.h"
#include "koopman/models/Model.h"
#include "koopman/models/ModelSizing.h"
#include "koopman/prep/DelayEmbedding.h"

#include <memory>

namespace koopman {

class KernelKoopmanModel : public Model {
public:
    /// Throws InputError when the kernel's p does not match the model's, or when the kind and
    /// rollout need more than the outputs of the lifted state (supports()).
    KernelKoopmanModel(KoopmanKind kind, ModelConfig config,
                       std::shared_ptr<const LiftedKernel> kernel);

    /// True when the kernel route can fit `kind` with `rollout`: KNM always, KLM and KBM with
    /// the relifted rollout.
    [[nodiscard]] static bool supports(KoopmanKind kind, Rollout rollout);

    /// Rebuilds a fitted model from toJson(); `kernel` is the saved basis's kernel.
    [[nodiscard]] static std::unique_ptr<KernelKoopmanModel>
    fromJson(KoopmanKind kind, const nlohmann::json& saved,
             std::shared_ptr<const LiftedKernel> kernel);

    [[nodiscard]] std::string id() const override;
    [[nodiscard]] const ModelConfig& config() const override { return config_; }
    [[nodiscard]] ModelDimensions dimensions() const override;
    void fit(const std::vector<Part>& scaledTrain, CancelFlag cancel = nullptr) override;
    [[nodiscard]] Trajectory simulate(const Part& scaledPart) const override;
    [[nodiscard]] Trajectory predictAhead(const Part& scaledPart, int horizon) const override;
    /// {"model", "route": "kernel", "parameters", "basis" (the kernel's {id, variables,
    /// parameters}), "lifted_dim", "points" (K x (q + m), rows [ζ_kᵀ u_kᵀ]), "weights" (K x n)}.
    [[nodiscard]] nlohmann::json toJson() const override;

    [[nodiscard]] bool fitted() const { return fitted_; }
    /// ŷ_{k+1} = W r(ζ, u) of every row [ζᵀ uᵀ] of `points` (B x (q + m)) into `y` (B x n).
    void predict(const Matrix& points, Matrix& y) const;
    [[nodiscard]] const Matrix& points() const { return points_; }   ///< K x (q + m)
    [[nodiscard]] const Matrix& weights() const { return weights_; } ///< K x n

private:
    /// The kernel's prepare() of the basis variables of rows [ζᵀ uᵀ].
    void prepare(const Matrix& points, Matrix& prepared) const;
    /// out(i, j) = r(a_i)·r(b_j) for the rows first… of two point sets and their prepare()d rows.
    void regressionKernel(const Eigen::Ref<const Matrix>& pointsA,
                          const Eigen::Ref<const Matrix>& preparedA,
                          const Eigen::Ref<const Matrix>& pointsB,
                          const Eigen::Ref<const Matrix>& preparedB, Eigen::Ref<Matrix> out) const;
    void requireFitted() const;

    KoopmanKind kind_;
    ModelConfig config_;
    DelayEmbedding embedding_;
    std::shared_ptr<const LiftedKernel> kernel_;
    Matrix points_;   ///< K x (q + m)
    Matrix prepared_; ///< K x kernel_->preparedColumns()
    Matrix weights_;  ///< K x n
    bool fitted_ = false;
};

} // namespace koopman
