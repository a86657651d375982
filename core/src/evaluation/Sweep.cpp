#include "koopman/evaluation/Sweep.h"

#include "koopman/Error.h"
#include "koopman/evaluation/FitGuard.h"
#include "koopman/evaluation/FitStatusOf.h"
#include "koopman/evaluation/MemoryBudget.h"
#include "koopman/evaluation/ParallelFor.h"
#include "koopman/models/BlasThreads.h"
#include "koopman/models/GramShare.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <tuple>

namespace koopman {

namespace {

using Clock = std::chrono::steady_clock;

void checkRequest(const SweepRequest& r, const PluginLookup& plugins) {
    if (r.models.empty())
        throw InputError("sweep: the list of models is empty");
    bool anyKoopman = false;
    for (const auto& id : r.models) {
        const ModelFactory* model = plugins.model ? plugins.model(id) : nullptr;
        if (!model)
            throw InputError("sweep: unknown model '" + id + "'");
        anyKoopman = anyKoopman || model->needsBasis();
    }
    if (anyKoopman && r.bases.empty())
        throw InputError("sweep: the list of bases is empty (a model with a basis needs one)");
    for (const auto& id : r.bases)
        if (!plugins.basis || !plugins.basis(id))
            throw InputError("sweep: unknown basis '" + id + "'");
    if (r.ssmBaseline && (!plugins.model || !plugins.model(r.baselineModel)))
        throw InputError("sweep: unknown baseline model '" + r.baselineModel + "'");
    if (r.degreeFrom < 1 || r.degreeTo < r.degreeFrom)
        throw InputError("sweep: the degree range (ρ) must be P1-P2 with 1 <= P1 <= P2, got " +
                         std::to_string(r.degreeFrom) + "-" + std::to_string(r.degreeTo));
    if (r.delaysFrom < 0 || r.delaysTo < r.delaysFrom)
        throw InputError("sweep: the delay range (d) must be D1-D2 with 0 <= D1 <= D2, got " +
                         std::to_string(r.delaysFrom) + "-" + std::to_string(r.delaysTo));
    if (!(r.validationFraction > 0.0 && r.validationFraction < 1.0))
        throw InputError("sweep: the validation fraction must lie strictly between 0 and 1, got " +
                         std::to_string(r.validationFraction));
    if (r.horizon < 0)
        throw InputError("sweep: horizon must be >= 0");
    for (const double lambda : r.ridges)
        if (!(lambda >= 0.0) || !std::isfinite(lambda))
            throw InputError("sweep: ridge (λ) values must be finite and >= 0, got " +
                             std::to_string(lambda));
    if (r.shard.count < 1 || r.shard.index < 1 || r.shard.index > r.shard.count)
        throw InputError("sweep: the shard must be I/N with 1 <= I <= N, got " +
                         std::to_string(r.shard.index) + "/" + std::to_string(r.shard.count));
}

/// The cells in the documented order: delays, model, basis, degree, λ; baselines last per d.
std::vector<SweepCell> planCells(const SweepRequest& r, const PluginLookup& plugins) {
    std::vector<SweepCell> cells;
    const std::vector<double> ridges =
        r.ridges.empty() ? std::vector<double>{r.common.ridge} : r.ridges;
    for (int d = r.delaysFrom; d <= r.delaysTo; ++d) {
        bool baselineDone = false;
        const auto addBaseline = [&](const std::string& id) {
            if (baselineDone)
                return;
            SweepCell c;
            c.model = id;
            c.delays = d;
            c.baseline = true;
            cells.push_back(std::move(c));
            baselineDone = true;
        };
        for (const auto& model : r.models) {
            if (!plugins.model(model)->needsBasis())
                continue;
            for (const auto& basis : r.bases)
                for (int rho = r.degreeFrom; rho <= r.degreeTo; ++rho)
                    for (const double lambda : ridges) {
                        SweepCell c;
                        c.basis = basis;
                        c.model = model;
                        c.degree = rho;
                        c.ridge = lambda;
                        c.ridgeSwept = !r.ridges.empty();
                        c.delays = d;
                        cells.push_back(std::move(c));
                    }
        }
        // A basis-free model among the models is a baseline too (one per delay count).
        for (const auto& model : r.models)
            if (!plugins.model(model)->needsBasis())
                addBaseline(model);
        if (r.ssmBaseline)
            addBaseline(r.baselineModel);
    }
    for (std::size_t k = 0; k < cells.size(); ++k)
        cells[k].position = k;
    return cells;
}

ModelConfig configOf(const SweepCell& cell, const ModelConfig& common) {
    ModelConfig c = common;
    c.model = cell.model;
    c.delays = cell.delays;
    if (!cell.baseline)
        c.ridge = cell.ridge;
    if (cell.baseline) {
        c.basis.clear();
        c.basisParams = nlohmann::json::object();
    } else {
        c.basis = cell.basis;
        if (!c.basisParams.is_object())
            c.basisParams = nlohmann::json::object();
        c.basisParams["degree"] = cell.degree;
    }
    return c;
}

FitRequest fitRequestOf(const SweepCell& cell, const SweepRequest& request,
                        const MachineRate& cellRate) {
    FitRequest fit;
    fit.config = configOf(cell, request.common);
    fit.maxMemoryBytes = request.maxMemoryBytes;
    fit.maxSeconds = request.maxSeconds;
    fit.rate = cellRate;
    fit.validationFraction = request.validationFraction;
    fit.horizon = request.horizon;
    return fit;
}

/// runFit never throws for a bad fit, but a cell must not stop the sweep even when
/// something escapes it (an InputError of this cell's delays, a bad_alloc while sizing):
/// such a cell gets the status and reason the one mapping gives, as inside runFit.
FitOutcome guardedFit(const Session& session, const FitRequest& request,
                      const PluginLookup& plugins, MemoryBudget* budget, CancelFlag cancel) {
    try {
        return runFit(session, request, plugins, budget, cancel);
    } catch (...) {
        FitOutcome o;
        o.config = request.config;
        o.status = statusOf(std::current_exception(), o.reason, cancel);
        o.train.status = o.status;
        o.test.status = o.status;
        return o;
    }
}

/// The ranking of METHOD.md §8: lower validation NRMSE wins; on a tie the lower degree
/// (the simpler model), then the larger λ (the more regularized one). A total order, so the
/// choice never depends on which thread finished first.
bool ranksBefore(const SweepCell& a, const SweepCell& b) {
    const auto sa = a.validationNrmse();
    const auto sb = b.validationNrmse();
    if (!sa || !sb)
        return sa.has_value(); // a cell without a validation NRMSE never wins
    if (*sa != *sb)
        return *sa < *sb;
    if (a.degree != b.degree)
        return a.degree < b.degree;
    return a.ridge > b.ridge;
}

using GroupKey = std::tuple<std::string, std::string, int>;

GroupKey groupOf(const SweepCell& c) {
    return GroupKey{c.basis, c.model, c.delays};
}

/// The guard's word on every cell at `cellRate`: its estimated flops and, when it would be
/// refused (or its plugin rejects it), why.
std::vector<PlannedCell> assessCells(const Session& session, const SweepRequest& request,
                                     const PluginLookup& plugins, const MachineRate& cellRate,
                                     const std::vector<SweepCell>& cells,
                                     const MemoryBudget* budget) {
    std::vector<PlannedCell> planned;
    planned.reserve(cells.size());
    for (const SweepCell& cell : cells) {
        PlannedCell p{cell, 0.0, {}};
        try {
            const GuardVerdict v =
                assessFit(session, fitRequestOf(cell, request, cellRate), plugins, budget);
            p.work = v.estimate.flops;
            if (v.refused())
                p.refusal = v.reason;
        } catch (const std::exception& e) {
            p.refusal = e.what(); // a cell its plugin rejects fails at once: zero work
        } catch (...) {
            p.refusal = "the guard could not estimate this cell";
        }
        planned.push_back(std::move(p));
    }
    return planned;
}

std::vector<std::size_t> orderByWork(const std::vector<PlannedCell>& planned) {
    std::vector<std::size_t> order(planned.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    // Stable: cells of equal cost keep the documented order.
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return planned[a].work > planned[b].work;
    });
    return order;
}

/// One fit of a cell: its refit (the fit whose numbers the cell reports) or its hold-out fit
/// (Algorithm 1). A cell's two fits are independent, so they run as two tasks: a wide cell
/// takes two cores instead of one while the others idle (soft3d's Fourier KBM ρ = 1: 148 s
/// and 153 s, one after the other). A cell the guard refuses is one task, refused at once.
struct CellTask {
    std::size_t cell = 0;
    FitPart part = FitPart::Both;
};

std::vector<CellTask> tasksOf(const std::vector<PlannedCell>& planned) {
    std::vector<CellTask> tasks;
    for (std::size_t i = 0; i < planned.size(); ++i) {
        if (!planned[i].refusal.empty()) {
            tasks.push_back({i, FitPart::Both});
            continue;
        }
        tasks.push_back({i, FitPart::RefitOnly});
        tasks.push_back({i, FitPart::ValidationOnly});
    }
    // Largest first, stable: tasks of equal cost keep the documented order, a cell's two
    // fits side by side.
    std::stable_sort(tasks.begin(), tasks.end(), [&](const CellTask& a, const CellTask& b) {
        return planned[a.cell].work > planned[b.cell].work;
    });
    return tasks;
}

/// The GramShare key of each task ("" for none): a cell's fit without its λ — the same
/// basis, degree, model and delays, and the same part (the hold-out fit scales its data
/// differently from the refit) — when at least two fits of the sweep have it.
std::vector<std::string> gramShareKeys(const std::vector<SweepCell>& cells,
                                       const std::vector<PlannedCell>& planned,
                                       const std::vector<CellTask>& tasks, GramShare& share) {
    std::vector<std::string> keys(tasks.size());
    std::map<std::string, int> users;
    for (std::size_t k = 0; k < tasks.size(); ++k) {
        const SweepCell& c = cells[tasks[k].cell];
        if (c.baseline || !planned[tasks[k].cell].refusal.empty())
            continue;
        std::ostringstream key;
        key << c.basis << '/' << c.model << '/' << c.degree << '/' << c.delays << '/'
            << static_cast<int>(tasks[k].part);
        keys[k] = key.str();
        ++users[keys[k]];
    }
    for (std::string& key : keys) {
        const auto it = users.find(key);
        if (it == users.end() || it->second < 2)
            key.clear();
    }
    for (const auto& [key, count] : users)
        if (count >= 2)
            share.expect(key, count);
    return keys;
}

/// What the progress weighs a cell by: a refused cell ends at once, so it is no work.
double progressWork(const PlannedCell& p) {
    return p.refusal.empty() ? p.work : 0.0;
}

/// Cells and BLAS threads share the cores: w parallel cells run on ⌊cores / w⌋ BLAS threads
/// each (never more than the BLAS would use alone), so the sweep never oversubscribes the
/// machine and a sweep of one cell at a time uses every core. The machine's rate was
/// measured on every core; a cell gets its share of it.
struct CellShare {
    int threads = 1;
    MachineRate rate;
};

CellShare cellShareOf(const SweepRequest& request, std::size_t cellCount) {
    const int workers =
        std::max(1, std::min(workerCount(request.jobs), static_cast<int>(cellCount)));
    CellShare share;
    share.threads = std::min(blasThreads(), blasThreadsPerCell(workerCount(0), workers));
    share.rate = request.rate;
    share.rate.flopsPerSecond *= double(share.threads) / double(std::max(1, workerCount(0)));
    return share;
}

} // namespace

std::vector<SweepCell> planSweepCells(const SweepRequest& request, const PluginLookup& plugins) {
    checkRequest(request, plugins);
    return planCells(request, plugins);
}

std::vector<std::size_t> shardPositions(std::size_t totalCells, SweepShard shard) {
    std::vector<std::size_t> positions;
    if (shard.count < 1 || shard.index < 1 || shard.index > shard.count)
        return positions;
    for (std::size_t k = std::size_t(shard.index - 1); k < totalCells;
         k += std::size_t(shard.count))
        positions.push_back(k);
    return positions;
}

void markBestCells(std::vector<SweepCell>& cells) {
    std::map<GroupKey, SweepCell*> leaders;
    for (SweepCell& cell : cells) {
        cell.best = cell.baseline && cell.validationNrmse().has_value();
        if (cell.baseline || !cell.validationNrmse())
            continue;
        SweepCell*& leader = leaders[groupOf(cell)];
        if (!leader || ranksBefore(cell, *leader))
            leader = &cell;
    }
    for (auto& [key, leader] : leaders)
        leader->best = true;
}

std::vector<std::size_t> largestFirst(const Session& session, const SweepRequest& request,
                                      const PluginLookup& plugins, const MachineRate& cellRate,
                                      const std::vector<SweepCell>& cells,
                                      const MemoryBudget* budget) {
    return orderByWork(assessCells(session, request, plugins, cellRate, cells, budget));
}

std::vector<PlannedCell> planSweep(const Session& session, const SweepRequest& request,
                                   const PluginLookup& plugins, const MemoryBudget* budget) {
    checkRequest(request, plugins);
    const std::vector<SweepCell> cells = planCells(request, plugins);
    return assessCells(session, request, plugins, cellShareOf(request, cells.size()).rate, cells,
                       budget);
}

SweepResult runSweep(const Session& session, const SweepRequest& request,
                     const PluginLookup& plugins, const SweepProgress& progress, CancelFlag cancel,
                     MemoryBudget* budget) {
    SweepMonitor monitor;
    if (progress)
        monitor = [&progress](const SweepStatus& s) {
            if (!s.finished.empty())
                progress(s.done, s.total, s.finished);
        };
    return runSweepWithStatus(session, request, plugins, monitor, std::move(cancel), budget);
}

SweepResult runSweepWithStatus(const Session& session, const SweepRequest& request,
                               const PluginLookup& plugins, const SweepMonitor& monitor,
                               CancelFlag cancel, MemoryBudget* budget) {
    checkRequest(request, plugins);
    const auto started = Clock::now();
    SweepResult result;
    result.request = request;
    result.cells = planCells(request, plugins);
    result.totalCells = result.cells.size();
    if (request.shard.count > 1) { // this shard's cells only, dealt round-robin
        std::vector<SweepCell> mine;
        for (const std::size_t k : shardPositions(result.cells.size(), request.shard))
            mine.push_back(std::move(result.cells[k]));
        result.cells = std::move(mine);
    }

    // One budget for all cells, so that parallel fits together stay inside the machine.
    std::unique_ptr<MemoryBudget> ownBudget;
    if (!budget) {
        ownBudget = request.maxMemoryBytes > 0.0
                        ? std::make_unique<MemoryBudget>(request.maxMemoryBytes, "the memory limit")
                        : std::make_unique<MemoryBudget>(MemoryBudget::systemDefaultBytes(),
                                                         "70% of MemAvailable");
        budget = ownBudget.get();
    }

    std::mutex mutex; // guards status, leaders, the monitor and model handovers
    std::map<GroupKey, SweepCell*> leaders;
    std::vector<char> ran(result.cells.size(), 0);

    // Every cell is planned at one share: the most tasks that can run at once (two a cell).
    const CellShare share = cellShareOf(request, 2 * result.cells.size());
    const ScopedBlasThreads cellBlasThreads(share.threads);

    // Each cell's two fits of METHOD.md §8 are two runFit tasks (tasksOf): the hold-out fit
    // that ranks the degree (test parts never take part) and the fit on all training data
    // whose numbers the cell reports; the cell is done when both are (mergeValidation). Only
    // the current leader of each group keeps its model, so a wide sweep never holds every
    // fitted model at once.
    // Largest first, so that the sweep does not end on one long cell while the other
    // workers idle; the result keeps the documented order. The same estimates weigh the
    // progress.
    const std::vector<PlannedCell> planned =
        assessCells(session, request, plugins, share.rate, result.cells, budget);
    const std::vector<CellTask> tasks = tasksOf(planned);
    std::vector<int> partsLeft(result.cells.size(), 0);
    for (const CellTask& t : tasks)
        ++partsLeft[t.cell];
    std::vector<FitOutcome> holdOut(result.cells.size()); // the hold-out fits, until merged
    // The fits of a cell that differ only in λ stream one Gram (GramShare.h).
    GramShare grams;
    std::vector<std::string> gramKeys = gramShareKeys(result.cells, planned, tasks, grams);
    SweepStatus status;
    status.total = static_cast<int>(result.cells.size());
    for (const PlannedCell& p : planned)
        status.totalWork += progressWork(p);
    parallelFor(
        tasks.size(), request.jobs,
        [&](std::size_t position) {
            const CellTask task = tasks[position];
            const std::size_t i = task.cell;
            SweepCell& cell = result.cells[i];
            const std::string label =
                cell.label() + (task.part == FitPart::ValidationOnly ? " (hold-out fit)" : "");
            if (monitor) {
                const std::lock_guard<std::mutex> lock(mutex);
                status.running.push_back(label);
                status.finished.clear();
                monitor(status);
            }
            FitRequest fit = fitRequestOf(cell, request, share.rate);
            fit.part = task.part;
            const GramShareScope gramScope(gramKeys[position].empty() ? nullptr : &grams,
                                           gramKeys[position]);
            FitOutcome outcome = guardedFit(session, fit, plugins, budget, cancel);

            const std::lock_guard<std::mutex> lock(mutex);
            (task.part == FitPart::ValidationOnly ? holdOut[i] : cell.outcome) = std::move(outcome);
            const auto runningTask = std::find(status.running.begin(), status.running.end(), label);
            if (runningTask != status.running.end())
                status.running.erase(runningTask);
            partsLeft[i] -= 1;
            if (partsLeft[i] > 0)
                return; // the cell's other fit is still running: no cell finished yet
            if (task.part != FitPart::Both)
                mergeValidation(cell.outcome, holdOut[i]);
            holdOut[i] = FitOutcome{};
            ran[i] = 1;
            if (!cell.baseline) {
                SweepCell*& leader = leaders[groupOf(cell)];
                if (!cell.validationNrmse()) {
                    cell.outcome.model.reset();
                } else if (!leader || ranksBefore(cell, *leader)) {
                    if (leader)
                        leader->outcome.model.reset();
                    leader = &cell;
                } else {
                    cell.outcome.model.reset();
                }
            }
            ++status.done;
            status.doneWork += progressWork(planned[i]);
            status.finished = cell.label();
            if (monitor)
                monitor(status);
        },
        cancel);

    // The leaders above only decide which models to keep; the marks are markBestCells', the
    // one ranking a merged sharded sweep uses too (the same cells under a total order).
    markBestCells(result.cells);

    if (cancel && cancel->load()) {
        result.cancelled = true;
        std::vector<SweepCell> finished;
        for (std::size_t i = 0; i < result.cells.size(); ++i)
            if (ran[i])
                finished.push_back(std::move(result.cells[i]));
        result.cells = std::move(finished);
    }
    result.gramsShared = grams.reused();
    result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return result;
}

} // namespace koopman
