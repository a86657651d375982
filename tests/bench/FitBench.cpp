// Whole fits through runFit on the paper-shaped sessions. The iteration time is the fit
// alone (FitOutcome::fitSeconds: lifting, streaming the Gram, the solve, for the validation
// fit and the refit), reported beside the bound K·N²/rate + solve with the machine's
// calibrated DSYRK rate and the measured eigen solve of an N x N Gram, and beside the same
// bound with the cross product RᵀT (2·K·N·t at the DGEMM rate) added.
#include "BenchSupport.h"

#include "koopman/evaluation/FitRunner.h"

#include <benchmark/benchmark.h>

#include <string>

namespace {

void fitBench(benchmark::State& state, const koopman::Session& session, const std::string& basis,
              const std::string& model) {
    koopman::FitRequest request;
    request.config.model = model;
    request.config.basis = basis;
    request.config.basisParams = {{"degree", int(state.range(0))}};
    request.config.delays = 1;
    koopman::FitOutcome outcome;
    for (auto _ : state) {
        outcome = koopman::runFit(session, request, kwbench::plugins());
        if (outcome.status == koopman::FitStatus::Refused ||
            outcome.status == koopman::FitStatus::Failed) {
            state.SkipWithError(outcome.reason.c_str());
            return;
        }
        state.SetIterationTime(outcome.fitSeconds);
    }
    const double n = double(outcome.dims.regressorDim);
    // Pairs k = d … K−2 of a part are as many as its scored samples k = d+1 … K−1.
    const double k = double(outcome.train.samples);
    const double targets = double(outcome.dims.targetDim);
    const kwbench::BlasRates& rates = kwbench::blasRates();
    const double solve = kwbench::gramSolveSeconds(koopman::Index(n), koopman::Index(targets));
    const double bound = k * n * n / rates.syrk + solve;
    const double boundWithCross = kwbench::gramFormBoundSeconds(k, n, targets);
    state.counters["K"] = k;
    state.counters["N"] = n;
    state.counters["t"] = targets;
    state.counters["solve_s"] = solve;
    state.counters["bound_s"] = bound;
    state.counters["bound+cross_s"] = boundWithCross;
    state.counters["fit/bound"] = outcome.fitSeconds / bound;
    state.counters["fit/bound+cross"] = outcome.fitSeconds / boundWithCross;
    state.counters["fit_GFLOP/s"] =
        (k * n * n + 2.0 * k * n * targets) / outcome.fitSeconds * 1e-9;
    // The share of the calibrated machine rate the whole fit achieved on its Gram and cross
    // product (lifting and the solve count as time, not flops: 1 would be the bare DSYRK).
    state.counters["fit/machine_rate"] =
        (k * n * n + 2.0 * k * n * targets) / outcome.fitSeconds / rates.syrk;
    state.counters["syrk_GFLOP/s"] = rates.syrk * 1e-9;
    state.counters["gemm_GFLOP/s"] = rates.gemm * 1e-9;
}

void BM_Fit2dKlmMonomial(benchmark::State& s) { fitBench(s, kwbench::soft2dSession(), "monomial", "linear"); }
void BM_Fit2dKnmFourier(benchmark::State& s) { fitBench(s, kwbench::soft2dSession(), "fourier", "nonlinear"); }
void BM_Fit3dKlmMonomial(benchmark::State& s) { fitBench(s, kwbench::soft3dSession(), "monomial", "linear"); }
void BM_Fit3dKbmMonomial(benchmark::State& s) { fitBench(s, kwbench::soft3dSession(), "monomial", "bilinear"); }
void BM_Fit3dKnmMonomial(benchmark::State& s) { fitBench(s, kwbench::soft3dSession(), "monomial", "nonlinear"); }

BENCHMARK(BM_Fit2dKlmMonomial)->Arg(5)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Fit2dKnmFourier)->DenseRange(2, 3)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Fit3dKlmMonomial)->DenseRange(3, 4)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Fit3dKbmMonomial)->Arg(3)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Fit3dKnmMonomial)->Arg(4)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1);

} // namespace
