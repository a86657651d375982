#pragma once
/// @file KoopmanMpc.h
/// @brief Koopman model predictive control (METHOD.md §10): a fitted KLM's condensed
/// prediction over a horizon, a box-constrained QP per sample solved by ALGLIB's minqp,
/// warm-started from the shifted previous plan. Everything here is in the model's scaled units;
/// koopman::ClosedLoop (ClosedLoop.h) converts to and from the rig's units.
#include "koopman/Types.h"
#include "koopman/prep/DelayEmbedding.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace koopman {

struct SavedModel;
class DenseQp;

/// @brief The lifted model the controller plans with: z_{k+1} = A z_k + Σ_i u_{k,i} H_i z_k +
/// B u_k, ŷ_k = C z_k, and the lifting z = ψ(ζ) of the delay embedding ζ (METHOD.md §3, §5,
/// §6). A KLM has no H_i; a KBM's are linearized along the previous plan every sample.
struct LiftedPredictor {
    Matrix a;              ///< N x N
    Matrix b;              ///< N x m
    Matrix c;              ///< n x N
    std::vector<Matrix> h; ///< the KBM's H_i (m of N x N); empty for a KLM
    DelayEmbedding embedding;
    std::function<Vector(const Vector&)> lift; ///< ζ (q) -> z (N)

    [[nodiscard]] bool bilinear() const { return !h.empty(); }
    /// One step of the model: A z + Σ_i u_i H_i z + B u.
    [[nodiscard]] Vector step(const Vector& z, const Vector& u) const;
};

/// The predictor of a saved Koopman linear or bilinear model, its lifting the model's own ψ.
/// Throws RefusedError naming the model for anything else: a KNM (nonlinear in u), the SSM
/// (not a lifted model) and a model on the kernel route (it keeps no explicit A and B).
[[nodiscard]] LiftedPredictor liftedPredictorOf(const SavedModel& saved);

/// The minqp algorithm a controller uses (docs/control.md says which is the default, and why).
enum class QpAlgorithm { QuickQp, Bleic, DenseAul, DenseIpm };
[[nodiscard]] const char* toString(QpAlgorithm algorithm);
/// Throws InputError listing the names for anything but quickqp, bleic, dense-aul, dense-ipm.
[[nodiscard]] QpAlgorithm qpAlgorithmFromString(const std::string& name);

/// @brief The controller's choices, in scaled units. Weights are diagonals (Q: n, R and S: m).
struct MpcSettings {
    int horizon = 10; ///< N_p
    Vector q;         ///< output weights (n); METHOD.md's default I
    Vector r;         ///< input weights (m); default 0.01
    Vector s;         ///< input-rate weights (m); default 1
    Vector uMin;      ///< lowest input (m), scaled
    Vector uMax;      ///< highest input (m), scaled
    QpAlgorithm algorithm = QpAlgorithm::QuickQp;
    double budgetSeconds = 0.1; ///< a solve taking longer is late
    /// Optional output bounds over the horizon (n each, scaled; ±infinity for a side without
    /// one; both empty: none). Soft, so that a plan always exists: one slack ε_j ≥ 0 per
    /// output widens them, at the cost ρ (ε_j + ½ ε_j²) on top of METHOD.md §10's.
    Vector yMin;
    Vector yMax;
    double boundWeight = 1e3; ///< ρ: large enough that a feasible bound holds exactly
};

/// The weights of METHOD.md §10's defaults (Q = I, R = 0.01 I, S = I) times the given scalars.
[[nodiscard]] MpcSettings defaultMpcSettings(int outputs, int inputs, double q = 1.0,
                                             double r = 0.01, double s = 1.0);

/// @brief One sample's decision.
struct MpcDecision {
    Vector u;                  ///< the input to apply (m, scaled)
    Vector plan;               ///< the plan it came from (N_p·m, scaled; the shifted previous
                               ///< plan when the solve was late)
    double solveSeconds = 0.0; ///< wall time of the QP solve
    bool late = false;         ///< failed or over budget: the previous plan's next input applied
    double boundSlack = 0.0;   ///< the largest ε_j: how far the plan had to widen a bound
    std::string failure;       ///< why, when late
};

/// @brief The controller. For a KLM, F, G and the Hessian are formed once from the predictor
/// and per sample only the linear term changes. For a KBM every sample takes one SQP step: the
/// model is rolled out along the shifted previous plan Ū and linearized there (A_j = A +
/// Σ_i ū_{j,i} H_i, B_j = B + [H_1 z̄_j … H_m z̄_j]), giving Ŷ ≈ w + G U with w = Ȳ − G Ū in
/// place of F z_k, and G, H formed again.
///
/// The cost over U = [u_k; …; u_{k+N_p−1}] is
///   Σ_i (ŷ_{k+i} − r_{k+i})ᵀ Q (ŷ_{k+i} − r_{k+i})
///       + u_{k+i−1}ᵀ R u_{k+i−1} + Δu_{k+i−1}ᵀ S Δu_{k+i−1}
///   = Uᵀ H U + 2 gᵀ U + const,
/// with Ŷ = F z_k + G U, H = GᵀQ̄G + R̄ + DᵀS̄D, g = GᵀQ̄ (F z_k − r̄) − DᵀS̄ e,
/// e = [u_{k−1}; 0; …] and D the first-difference matrix.
class KoopmanMpc {
public:
    /// Throws InputError for a horizon < 1, weights of the wrong length or negative, a bound
    /// pair with min > max, or matrices whose shapes do not agree.
    KoopmanMpc(LiftedPredictor predictor, MpcSettings settings);
    ~KoopmanMpc();
    KoopmanMpc(const KoopmanMpc&) = delete;
    KoopmanMpc& operator=(const KoopmanMpc&) = delete;

    [[nodiscard]] const Matrix& f() const { return f_; }       ///< (N_p·n) x N
    [[nodiscard]] const Matrix& g() const { return g_; }       ///< (N_p·n) x (N_p·m)
    [[nodiscard]] const Matrix& hessian() const { return h_; } ///< (N_p·m) x (N_p·m)
    [[nodiscard]] const MpcSettings& settings() const { return settings_; }
    [[nodiscard]] const LiftedPredictor& predictor() const { return predictor_; }

    /// z_k = ψ(ζ_k) from the rows of measured outputs y (K x n) and applied inputs u (K x m),
    /// scaled; k ≥ d (DelayEmbedding::at).
    [[nodiscard]] Vector relift(const Matrix& y, const Matrix& u, Index k) const;
    /// The linear term g for state z, the reference preview (N_p x n: r_{k+1} … r_{k+N_p})
    /// and the last applied input. For a KBM, of the last linearize() (z is not used).
    [[nodiscard]] Vector linearTerm(const Vector& z, const Matrix& preview,
                                    const Vector& previousInput) const;
    /// KBM only: rolls the model out from z along `nominal` (N_p·m) and sets G, the offset w
    /// and the Hessian of the linearization there. Throws InputError for a KLM.
    void linearize(const Vector& z, const Vector& nominal);
    /// w of the last linearize(): the predicted outputs minus G times the nominal plan.
    [[nodiscard]] const Vector& offset() const { return offset_; }

    /// Plans from z_k and applies the first input; warm-started from the previous plan shifted
    /// by one sample (the last input repeated). Before the first call the previous plan holds
    /// `previousInput` throughout.
    [[nodiscard]] MpcDecision decide(const Vector& z, const Matrix& preview,
                                     const Vector& previousInput);
    /// Forgets the previous plan (a new run).
    void restart();

private:
    [[nodiscard]] bool hasOutputBounds() const { return settings_.yMin.size() > 0; }
    [[nodiscard]] Index slackCount() const; ///< n with output bounds, else 0
    [[nodiscard]] Vector qpLowerBound() const; ///< uMin over the horizon, then ε ≥ 0
    [[nodiscard]] Vector qpUpperBound() const;
    [[nodiscard]] Matrix qpHessian() const;    ///< H, then ρ I for the slacks
    /// The output-bound rows of the QP for the predicted outputs at U = 0 (F z_k, or a KBM's
    /// offset w): yMin − ε ≤ ŷ ≤ yMax + ε for every sample of the horizon.
    void setOutputBoundRows(const Vector& free);
    void formHessian(); ///< h_ and gq_ from g_ and the weights

    LiftedPredictor predictor_;
    MpcSettings settings_;
    Matrix f_, g_, h_;
    Matrix gq_;     ///< Gᵀ Q̄, the part of g that multiplies the predicted error
    Matrix d_;      ///< the first-difference matrix D
    Vector offset_; ///< KBM: w = Ȳ − G Ū of the last linearization
    Vector plan_;   ///< the previous plan (empty before the first decision)
    std::unique_ptr<DenseQp> qp_;
};

} // namespace koopman
