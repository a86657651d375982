#pragma once
/// @file Sweep.h
/// @brief Algorithm 1 of the paper (METHOD.md §8): every basis × model × degree (× delay
/// count) fitted on a thread pool, the best degree per (basis, model, delays) chosen on a
/// validation hold-out, every cell refit on all training data, and the SSM baseline.
#include "koopman/data/Session.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/Improvement.h"
#include "koopman/models/ModelConfig.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace koopman {

class MemoryBudget;

/// @brief One of `count` shards of a sweep (docs/cluster.md): the cells at positions
/// k = index−1, index−1+count, … of the documented order (round-robin).
struct SweepShard {
    int index = 1; ///< I, 1-based
    int count = 1; ///< N; 1: the whole sweep
};

/// @brief What `koopman-cli sweep` asks for.
struct SweepRequest {
    std::vector<std::string> bases;  ///< basis plugin ids
    std::vector<std::string> models; ///< model plugin ids; a model without a basis (ssm)
                                     ///< here is the same as `ssmBaseline`
    int degreeFrom = 1;              ///< ρ1
    int degreeTo = 1;                ///< ρ2 (inclusive)
    int delaysFrom = 1;              ///< d1
    int delaysTo = 1;                ///< d2 (inclusive)
    /// λ values to sweep as one more grid dimension: Algorithm 1's hold-out picks the best
    /// (ρ, λ) of each basis, model and d. Empty: common.ridge alone (no λ in the labels).
    std::vector<double> ridges;
    bool ssmBaseline = false;          ///< one SSM cell per delay count
    std::string baselineModel = "ssm"; ///< plugin id of the baseline
    double validationFraction = 0.2;   ///< F of METHOD.md §8, in (0, 1)
    int horizon = 0;                   ///< h-step-ahead NRMSE as well when > 0
    double maxMemoryBytes = 0.0;       ///< 0: what the machine has available
    /// Per cell (FitRequest::maxSeconds): an unattended sweep cannot run for days; 0: none.
    double maxSeconds = 600.0;
    /// The machine's rate on every core (machineRate); each cell's time estimate uses the
    /// share of it that its BLAS threads get.
    MachineRate rate;
    int jobs = 0; ///< worker threads; 0: all cores
    /// Ridge, rollout, SSM order and extra basis parameters (seed, sigma) shared by every
    /// cell; model, basis, degree and delays are set per cell.
    ModelConfig common;
    /// Fit only this shard's cells (SweepParts.h). Not part of toJson: every shard of a
    /// sweep has the same grid.
    SweepShard shard;
};

/// @brief One combination of the sweep: its fit on all training data, with the validation
/// fit (on the first 1−F of each training part, scored on the last F) inside.
struct SweepCell {
    std::string basis; ///< "" for the baseline
    std::string model;
    int degree = 0; ///< 0 for the baseline (no basis)
    int delays = 1;
    double ridge = 0.0;      ///< λ of this cell (common.ridge when no ridges are swept)
    bool ridgeSwept = false; ///< the sweep has a λ grid: the label names λ
    bool baseline = false;
    bool best = false;  ///< the selected degree of its (basis, model, delays) group
    std::size_t position = 0; ///< its place in the documented order of the whole grid
    /// runFit with validationFraction F: train/test numbers of the fit on all training data
    /// (equal to `fit`'s), and `validation` of the hold-out fit. `model` is kept only for
    /// the best cells and the baselines (what a report's traces need).
    FitOutcome outcome;

    /// "monomial/linear degree=2 d=1", "monomial/linear degree=2 λ=1e-06 d=1", "ssm d=1".
    [[nodiscard]] std::string label() const;
    /// The validation NRMSE that ranks the cell; null when the validation fit was refused,
    /// failed, diverged or has no NRMSE (such a cell never wins).
    [[nodiscard]] std::optional<double> validationNrmse() const;
};

/// @brief Everything a sweep produced, in a fixed cell order (independent of `jobs`):
/// delays, then model, then basis, then degree, as requested; baseline cells after the
/// Koopman cells of their delay count.
struct SweepResult {
    SweepRequest request;
    std::vector<SweepCell> cells;
    bool cancelled = false;  ///< true when the cancel flag stopped it (cells are then partial)
    std::size_t totalCells = 0; ///< cells of the whole grid (more than `cells` for a shard)
    double seconds = 0.0;    ///< wall time of the whole sweep
    /// Fits that took the Gram a fit of the same cell at another λ streamed (GramShare.h)
    /// instead of streaming their own.
    int gramsShared = 0;

    /// The baseline cell with `delays` delays, or null.
    [[nodiscard]] const SweepCell* baselineFor(int delays) const;
    /// Improvement of a Koopman cell over the baseline of its delay count (nulls when there
    /// is none, or either NRMSE is null).
    [[nodiscard]] Improvement improvementOf(const SweepCell& cell) const;
    /// The best cell of (basis, model, delays), or null when no degree of it validated.
    [[nodiscard]] const SweepCell* bestOf(const std::string& basis, const std::string& model,
                                          int delays) const;

    /// One result: the cell's `fit` JSON object plus "best", "validation" and
    /// "improvement_over_ssm".
    [[nodiscard]] nlohmann::json cellJson(const SweepCell& cell) const;
    /// `{ "results": [...], "baseline": [...], "request": {...}, "seconds": … }`
    [[nodiscard]] nlohmann::json toJson() const;
};

/// Called after each cell, from a worker thread but never concurrently: `done` of `total`
/// cells, and the label of the one that just finished.
using SweepProgress = std::function<void(int done, int total, const std::string& label)>;

/// @brief A cell of a sweep before it runs, with the guard's word on it (assessFit at the
/// rate the cell will get, as runSweep asks it).
struct PlannedCell {
    SweepCell cell;      ///< basis, model, degree, delays and λ; no outcome yet
    double work = 0.0;   ///< the guard's estimated flops (what largestFirst orders by); 0
                         ///< when the estimate throws
    std::string refusal; ///< why the guard or a plugin would refuse the cell; "" if it runs
};

/// @brief Where a running sweep stands, by the guard's per-cell work estimates: which cells
/// run now and how much of the estimated work is done, so that one large cell does not sit
/// at a cell count's share and then jump.
struct SweepStatus {
    int done = 0;  ///< cells finished
    int total = 0; ///< cells of the sweep
    /// Labels of the cells started and not yet finished, in the order they started.
    std::vector<std::string> running;
    std::string finished;   ///< the cell that just finished; "" when one just started
    double doneWork = 0.0;  ///< estimated flops of the finished cells
    double totalWork = 0.0; ///< estimated flops of every cell

    /// doneWork / totalWork in [0, 1]; done / total when no cell has an estimate.
    [[nodiscard]] double fraction() const;
};

/// Called when a cell starts and when it finishes, from a worker thread but never
/// concurrently.
using SweepMonitor = std::function<void(const SweepStatus&)>;

/// The cells runSweep would run for `request`, in the documented order, each with the
/// guard's estimate and verdict; nothing is fitted. Throws InputError for a bad request
/// (as runSweep does).
[[nodiscard]] std::vector<PlannedCell> planSweep(const Session& session,
                                                 const SweepRequest& request,
                                                 const PluginLookup& plugins,
                                                 const MemoryBudget* budget = nullptr);

/// Throws InputError for a bad request (unknown plugin id, empty lists, degree or delay
/// range out of order, F outside (0, 1)). Never throws for a bad fit: refused, failed and
/// diverged cells come back with their status and the sweep goes on. `budget` is shared by
/// all cells (null: the sweep makes one from request.maxMemoryBytes).
[[nodiscard]] SweepResult runSweep(const Session& session, const SweepRequest& request,
                                   const PluginLookup& plugins, const SweepProgress& progress = {},
                                   CancelFlag cancel = nullptr, MemoryBudget* budget = nullptr);

/// The cells of a request in the documented order (delays, model, basis, degree, λ; the
/// baseline after the Koopman cells of its delay count), not yet fitted, `position` set.
/// Throws InputError for a bad request, as runSweep.
[[nodiscard]] std::vector<SweepCell> planSweepCells(const SweepRequest& request,
                                                    const PluginLookup& plugins);

/// The positions (into planSweepCells) that `shard` fits: k with k mod count = index − 1.
[[nodiscard]] std::vector<std::size_t> shardPositions(std::size_t totalCells, SweepShard shard);

/// Sets every cell's `best` as runSweep does: a baseline with a validation NRMSE, and in each
/// (basis, model, delays) group the cell that ranks first (lowest validation NRMSE, then the
/// lower degree, then the larger λ; a cell without one never wins).
void markBestCells(std::vector<SweepCell>& cells);

/// runSweep, telling `monitor` every start and finish of a cell (SweepStatus) instead of
/// the finished cells alone.
[[nodiscard]] SweepResult runSweepWithStatus(const Session& session, const SweepRequest& request,
                                             const PluginLookup& plugins,
                                             const SweepMonitor& monitor,
                                             CancelFlag cancel = nullptr,
                                             MemoryBudget* budget = nullptr);

/// The order in which runSweep starts `cells` (positions into it): the largest estimated work
/// (assessFit's flops at `cellRate`) first, cells of equal cost in their documented order.
/// A cell whose estimate throws counts as zero work.
[[nodiscard]] std::vector<std::size_t>
largestFirst(const Session& session, const SweepRequest& request, const PluginLookup& plugins,
             const MachineRate& cellRate, const std::vector<SweepCell>& cells,
             const MemoryBudget* budget = nullptr);

/// The JSON of a request (for provenance and results.json).
[[nodiscard]] nlohmann::json toJson(const SweepRequest& request);

} // namespace koopman
