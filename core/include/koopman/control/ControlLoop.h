#pragma once
/// @file ControlLoop.h
/// @brief One closed-loop run's bookkeeping, sample by sample, in the rig's units: what both
/// the lock-step loop (runClosedLoop, the virtual arms) and the real-time one (the recorder's
/// MPC input source on a serial port) do with a KoopmanMpc, so that both relift, plan, clamp
/// and score exactly alike.
#include "koopman/control/KoopmanMpc.h"
#include "koopman/control/Reference.h"
#include "koopman/evaluation/SavedModel.h"
#include "koopman/rigs/Rig.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace koopman {

/// @brief What a run did (CONTRACT.md's control JSON).
struct ControlOutcome {
    std::optional<double> trackingNrmse; ///< null when a reference range is 0
    std::vector<std::optional<double>> perOutput;
    Index samples = 0; ///< recorded
    Index scored = 0;  ///< samples with t ≥ settle
    Index solves = 0;
    double medianMs = 0.0, p99Ms = 0.0, maxMs = 0.0; ///< per-sample solve times
    Index lateSolves = 0;
    std::string status = "ok";
    std::filesystem::path runFile;
};

/// @brief The outputs the last plan predicts, in the outputs' units: row i is ŷ at sample
/// `first + i` (i = 0 … N_p), from the state the plan started at (i = 0) stepped through the
/// model with the plan's inputs. `first` is −1 before any plan was made.
struct PlannedOutputs {
    Index first = -1;
    Matrix outputs; ///< (N_p + 1) x n
};

/// @brief The loop around a KoopmanMpc for one run of at most `samples` samples. Sample k's
/// measured outputs and applied inputs are kept (scaled, as the model sees them) so that every
/// decision relifts z_k = ψ(ζ_k) from them (METHOD.md §10); before ζ_k exists (k < d) the rig
/// rests at each input channel's MIN. Inputs leave in the rig's units, clamped into each
/// channel's MIN … MAX.
class ControlLoop {
public:
    /// `inputs` are the rig's `in` channels (their ranges). Throws InputError for a reference
    /// whose width is not the model's outputs, an empty reference, or samples ≤ d.
    ControlLoop(const SavedModel& saved, KoopmanMpc& mpc, const Reference& reference,
                std::vector<RigChannel> inputs, Index samples);

    [[nodiscard]] Index samples() const { return y_.rows(); }
    /// Each input channel's MIN: what the rig is given while there is no ζ_k (k < d).
    [[nodiscard]] Vector restDuties() const;
    /// r_k in the outputs' units (the last value held past the reference's end).
    [[nodiscard]] Vector referenceAt(Index k) const;

    /// Lock-step (no computation delay): y_k is measured and u_k is decided from it and the
    /// inputs applied before k. Call applied(k, …) with what the rig then applied.
    [[nodiscard]] Vector decideAt(Index k, const Vector& outputs);
    /// Real time: sample k arrived with y_k and u_k (the duties already applied during it).
    void record(Index k, const Vector& outputs, const Vector& applied);
    /// Real time: the input for k + 1, once sample k is recorded. The one sample of
    /// computation delay is modelled: z_k is relifted and stepped once through the model with
    /// u_k, z_{k+1} = A z_k + B u_k (+ Σ_i u_{k,i} H_i z_k), and the plan starts from there with
    /// the reference previewed from r_{k+2} on. When a sample ζ_k needs is missing (dropped),
    /// the input is held (u_k again) without a solve.
    [[nodiscard]] Vector decideNext(Index k);
    /// Records the duties the rig applied during sample k (lock-step).
    void applied(Index k, const Vector& duties);

    /// The last plan's predicted outputs (the live plot's prediction over the horizon). Rolled
    /// out through the model's own step (a KBM's bilinear one too), so for a KLM it equals the
    /// condensed F z + G U the QP used. Costs N_p model steps; call it only when it is wanted.
    [[nodiscard]] PlannedOutputs plannedOutputs() const;

    /// Tracking NRMSE over the recorded samples with t = k·ts ≥ settle, and the solve times.
    [[nodiscard]] ControlOutcome outcome(double settle, double ts) const;
    /// The `recording.control` entry: `details`, the horizon, the weight diagonals, qp and
    /// settle; with `outcome`, also its tracking_nrmse and late_solves.
    [[nodiscard]] nlohmann::json entry(const nlohmann::json& details, double settle,
                                       const ControlOutcome* outcome = nullptr) const;

private:
    void measured(Index k, const Vector& outputs);
    [[nodiscard]] bool known(Index from, Index to) const; ///< rows from … to all recorded
    [[nodiscard]] Vector physical(const Vector& scaledInput) const;
    void count(const MpcDecision& decision);
    void keepPlan(Index first, const Vector& start, const MpcDecision& decision);

    const SavedModel& saved_;
    KoopmanMpc& mpc_;
    const Reference& reference_;
    std::vector<RigChannel> inputs_;
    Matrix y_, u_;           ///< scaled, one row per sample index k
    Matrix yPhysical_;       ///< the outputs as measured
    std::vector<char> seen_; ///< row k holds y_k (and u_k once applied)
    std::vector<Index> order_; ///< the recorded k, in arrival order
    std::vector<double> solveMs_;
    Index late_ = 0;
    Index planFirst_ = -1; ///< the sample the last plan starts at (its state planStart_)
    Vector planStart_, plan_;
};

/// Tracking NRMSE of METHOD.md §10 over rows `first` … of y and r (K x n): §7's NRMSE with
/// the reference in place of the measurement (its range the denominator), per output.
[[nodiscard]] std::vector<std::optional<double>>
trackingNrmsePerOutput(const Matrix& y, const Matrix& r, Index first);

} // namespace koopman
