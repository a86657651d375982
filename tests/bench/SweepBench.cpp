// The paper-shaped sweep (Algorithm 1, METHOD.md §8) on both virtual arms: five bases x the
// three Koopman models x ρ = 1–3, d = 1, on all cores — the run docs/performance.md compares
// with tests/bench/numpy_yardstick.py. Wall time, one run; also the sum of the cells' own fit
// times and how many cells were fitted, diverged or refused (a refused cell costs nothing).
// And a ridge grid, whose cells of one degree share their Gram, against the same cells
// without sharing.
#include "BenchSupport.h"

#include "koopman/evaluation/Sweep.h"

#include <benchmark/benchmark.h>

namespace {

void paperSweep(benchmark::State& state, const koopman::Session& session) {
    koopman::SweepRequest r;
    r.bases = {"monomial", "hermite", "gaussian", "sparse-fourier", "fourier"};
    r.models = {"linear", "bilinear", "nonlinear"};
    r.degreeFrom = 1;
    r.degreeTo = 3;
    r.jobs = 0;
    koopman::SweepResult result;
    for (auto _ : state)
        result = koopman::runSweep(session, r, kwbench::plugins());
    double fitSeconds = 0.0;
    int refused = 0;
    int diverged = 0;
    for (const auto& c : result.cells) {
        fitSeconds += c.outcome.fitSeconds;
        refused += c.outcome.status == koopman::FitStatus::Refused;
        diverged += c.outcome.status == koopman::FitStatus::Diverged;
    }
    state.counters["cells"] = double(result.cells.size());
    state.counters["refused"] = refused;
    state.counters["diverged"] = diverged;
    state.counters["sum_fit_s"] = fitSeconds;
}

/// A ridge grid on soft2d: the cells of one (basis, model, ρ) at four λ share each fit
/// part's Gram (GramShare.h). Timed against the same cells swept one λ at a time, where
/// nothing is shared: `shared_s`, `one_lambda_at_a_time_s`, `grams_shared`.
void BM_RidgeSweep2d(benchmark::State& state) {
    koopman::SweepRequest r;
    r.bases = {"monomial", "hermite", "fourier"};
    r.models = {"linear", "bilinear", "nonlinear"};
    r.degreeFrom = 1;
    r.degreeTo = 3;
    r.jobs = 0;
    const std::vector<double> ridges{1e-8, 1e-6, 1e-4, 1e-2};
    const koopman::Session& session = kwbench::soft2dSession();
    koopman::SweepResult result;
    double apart = 0.0;
    for (auto _ : state) {
        koopman::SweepRequest grid = r;
        grid.ridges = ridges;
        result = koopman::runSweep(session, grid, kwbench::plugins());
        apart = 0.0;
        for (const double lambda : ridges) {
            koopman::SweepRequest one = r;
            one.common.ridge = lambda;
            apart += koopman::runSweep(session, one, kwbench::plugins()).seconds;
        }
    }
    state.counters["cells"] = double(result.cells.size());
    state.counters["grams_shared"] = result.gramsShared;
    state.counters["shared_s"] = result.seconds;
    state.counters["one_lambda_at_a_time_s"] = apart;
}

void BM_PaperSweep2d(benchmark::State& s) { paperSweep(s, kwbench::soft2dSession()); }
void BM_PaperSweep3d(benchmark::State& s) { paperSweep(s, kwbench::soft3dSession()); }

BENCHMARK(BM_PaperSweep2d)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_PaperSweep3d)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_RidgeSweep2d)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

} // namespace
