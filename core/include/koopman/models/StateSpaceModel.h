#pragma once
/// @file StateSpaceModel.h
/// @brief The state-space baseline (SSM) of METHOD.md §6: a discrete LTI model identified by
/// N4SID on mean-removed scaled data, simulated from a least-squares initial state (§7).
#include "koopman/Types.h"
#include "koopman/data/Part.h"
#include "koopman/models/LtiSystem.h"
#include "koopman/models/Model.h"
#include "koopman/models/ModelConfig.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace koopman {

/// @brief The initial state x_0 that makes the outputs of `sys` best fit the first `samples`
/// rows of y (given the measured inputs u): min-norm least squares on
/// [C; CA; …; CA^{L-1}] x0 = y − (zero-state response), with singular values below
/// 1e-10·σ_max dropped (unobservable or unexcited directions get 0, never NaN).
[[nodiscard]] Vector fitInitialState(const LtiSystem& sys, const Matrix& u, const Matrix& y,
                                     Index samples);

/// METHOD.md §7: the window of the initial-state fit, L = min(K, max(50, 10·n_x)).
[[nodiscard]] Index initialStateWindow(Index samples, Index order);

/// @brief The SSM as a koopman::Model (plugin id "ssm").
///
/// fit(): pooled training means of inputs and outputs removed, N4SID (N4sid.h). simulate():
/// from k = 0 with the initial state of fitInitialState over the first L samples; the
/// trajectory has every row (first = 0), the caller scores rows d+1 … K−1. predictAhead(h):
/// see docs/ssm.md (state re-estimated from the last L measured samples up to j).
class StateSpaceModel final : public Model {
public:
    /// Unfitted model; the order (config.modelParams["order"]) 0 or unset = by the
    /// singular-value gap.
    explicit StateSpaceModel(ModelConfig config);

    /// n_x as requested: config.modelParams["order"], 0 when unset. Throws InputError naming
    /// the parameter for a value that is not an integer >= 0.
    [[nodiscard]] static int requestedOrder(const ModelConfig& config);

    /// Rebuilds a fitted model from toJson(). Throws InputError naming the bad field.
    [[nodiscard]] static StateSpaceModel fromJson(const nlohmann::json& saved);

    /// Dimensions before any fit (order known only when the user gave one).
    [[nodiscard]] static ModelDimensions dimensionsFor(const ModelConfig& config,
                                                       std::optional<int> fittedOrder);
    /// Memory and flops of fit + evaluation (the guard's input).
    [[nodiscard]] static ResourceEstimate estimateFor(const ModelConfig& config,
                                                      std::uint64_t trainingPairs,
                                                      std::uint64_t evaluatedSamples);

    [[nodiscard]] std::string id() const override { return "ssm"; }
    [[nodiscard]] const ModelConfig& config() const override { return config_; }
    [[nodiscard]] ModelDimensions dimensions() const override;
    void fit(const std::vector<Part>& scaledTrain, CancelFlag cancel = nullptr) override;
    [[nodiscard]] Trajectory simulate(const Part& scaledPart) const override;
    [[nodiscard]] Trajectory predictAhead(const Part& scaledPart, int horizon) const override;
    [[nodiscard]] nlohmann::json toJson() const override;
    /// What the `fit` JSON adds for the SSM: `ssm: {singular_values, order, order_rule}`,
    /// order_rule "user" or "sv-gap" (FitOutcome::toJson).
    [[nodiscard]] nlohmann::json fitSummary() const;

    [[nodiscard]] bool fitted() const { return fitted_; }
    [[nodiscard]] const LtiSystem& system() const { return system_; }
    [[nodiscard]] const RowVector& inputMean() const { return inputMean_; }
    [[nodiscard]] const RowVector& outputMean() const { return outputMean_; }
    /// Singular values of the projection P of the N4SID subspace step (N4sid.h), descending.
    [[nodiscard]] const Vector& singularValues() const { return singularValues_; }

private:
    void requireFitted(const Part& part) const;

    ModelConfig config_;
    bool fitted_ = false;
    LtiSystem system_;
    RowVector inputMean_;
    RowVector outputMean_;
    Vector singularValues_;
};

} // namespace koopman
