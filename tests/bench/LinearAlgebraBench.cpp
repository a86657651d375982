// The machine's dense rates (the BLAS's DSYRK and DGEMM the fits use, Eigen's own product for
// comparison) and the least squares of a KLM fit on the materialized regressor: the Gram
// route (RᵀR, RᵀT, truncated eigen solve) against a dense complete-orthogonal-decomposition
// solve of R itself.
#include "BenchSupport.h"

#include "koopman/data/Part.h"
#include "koopman/lifting/LiftedState.h"
#include "koopman/models/Blas.h"
#include "koopman/models/MinNormSolver.h"
#include "koopman/prep/DelayEmbedding.h"
#include "koopman/prep/Scaling.h"
#include "koopman/prep/SnapshotPairs.h"

#include <Eigen/Dense>
#include <benchmark/benchmark.h>

#include <memory>

namespace {

void BM_EigenGemm(benchmark::State& state) {
    const koopman::Index n = state.range(0);
    const koopman::Matrix a = koopman::Matrix::Random(n, n);
    const koopman::Matrix b = koopman::Matrix::Random(n, n);
    koopman::Matrix c(n, n);
    for (auto _ : state) {
        c.noalias() = a * b;
        benchmark::DoNotOptimize(c.data());
        benchmark::ClobberMemory();
    }
    state.counters["GFLOP/s"] = benchmark::Counter(2e-9 * double(n) * double(n) * double(n),
                                                   benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_EigenGemm)->Arg(2000)->Unit(benchmark::kMillisecond)->Iterations(3);

// The calibration the fit bounds use (BenchSupport's blasRates, every core).
void BM_BlasCalibration(benchmark::State& state) {
    for (auto _ : state)
        benchmark::DoNotOptimize(kwbench::blasRates());
    state.counters["syrk_GFLOP/s"] = kwbench::blasRates().syrk * 1e-9;
    state.counters["gemm_GFLOP/s"] = kwbench::blasRates().gemm * 1e-9;
    state.counters["eigen_gemm_GFLOP/s"] = kwbench::eigenGemmRate() * 1e-9;
}
BENCHMARK(BM_BlasCalibration)->Unit(benchmark::kMillisecond)->Iterations(1);

// The eigen solve of an N x N Gram with N right-hand sides (LAPACK DSYEVR and two DGEMMs).
void BM_GramSolve(benchmark::State& state) {
    const koopman::Index n = state.range(0);
    const koopman::Matrix r = koopman::Matrix::Random(2 * n, n);
    const koopman::Matrix gram = r.transpose() * r;
    const koopman::Matrix cross = koopman::Matrix::Random(n, n);
    for (auto _ : state) {
        const koopman::Matrix x = koopman::solveGram(gram, cross, 0.0);
        benchmark::DoNotOptimize(x.data());
    }
    state.counters["N"] = double(n);
    state.counters["9N^3_GFLOP/s"] = benchmark::Counter(
        9e-9 * double(n) * double(n) * double(n), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GramSolve)->Arg(1000)->Arg(2405)->Unit(benchmark::kMillisecond)->Iterations(1);

// The eigen solve of an N x N Gram with t < N/2 right-hand sides: the path of a KNM (t = n)
// and of a wide KBM (t ≈ N/4), DSYTRD + DSTEMR + DORMTR, which the guard's estimate counts
// as 4/3 N³ (the tridiagonalization) + 8 N² t (the reflectors and the tridiagonal's
// eigenvectors, there and back). Reported against that count, and against the time the
// same count takes at the calibrated rate.
void BM_GramSolveNarrow(benchmark::State& state) {
    const koopman::Index n = state.range(0), t = state.range(1);
    const koopman::Matrix r = koopman::Matrix::Random(2 * n, n);
    const koopman::Matrix gram = r.transpose() * r;
    const koopman::Matrix cross = koopman::Matrix::Random(n, t);
    for (auto _ : state) {
        const koopman::Matrix x = koopman::solveGram(gram, cross, 0.0);
        benchmark::DoNotOptimize(x.data());
    }
    const double nn = double(n), counted = 4.0 / 3.0 * nn * nn * nn + 8.0 * nn * nn * double(t);
    state.counters["N"] = nn;
    state.counters["t"] = double(t);
    state.counters["counted_GFLOP/s"] =
        benchmark::Counter(1e-9 * counted, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["counted_at_rate_s"] = counted / kwbench::blasRates().syrk;
}
BENCHMARK(BM_GramSolveNarrow)
    ->Args({1000, 2})
    ->Args({2405, 2})
    ->Args({4000, 2})
    ->Args({4000, 1000})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

/// The KLM regressor [ψ(ζ_k), u_k] and target ψ(ζ_{k+1}) of the soft3d session (d = 1).
struct Regression {
    koopman::Matrix r;
    koopman::Matrix t;
};

Regression klmRegression(int degree) {
    const auto& session = kwbench::soft3dSession();
    const auto train = koopman::partsOf(session, koopman::PartRole::Train);
    const auto scaling = koopman::Scaling::fromParts(train, session.inputs, session.outputs);
    std::vector<koopman::Part> scaled;
    for (const auto& p : train)
        scaled.push_back(scaling.scalePart(p));
    const koopman::DelayEmbedding embedding{session.outputCount(), session.inputCount(), 1};
    const auto pairs = koopman::snapshotPairs(scaled, embedding);
    const auto* plugin = kwbench::plugins().basis("monomial");
    if (!plugin)
        throw std::runtime_error("the monomial plugin is not built");
    const koopman::LiftedState lifted(std::shared_ptr<const koopman::Basis>(
        plugin->create(embedding.dimension(), {{"degree", degree}})));
    const koopman::Matrix z = lifted.lift(pairs.zeta);
    Regression out;
    out.r.resize(z.rows(), z.cols() + pairs.input.cols());
    out.r << z, pairs.input;
    out.t = lifted.lift(pairs.zetaNext);
    return out;
}

void BM_LeastSquaresGramRoute(benchmark::State& state) {
    using koopman::blas::Op;
    const Regression reg = klmRegression(int(state.range(0)));
    const double n = double(reg.r.cols()), k = double(reg.r.rows()), t = double(reg.t.cols());
    for (auto _ : state) {
        koopman::Matrix gram = koopman::Matrix::Zero(reg.r.cols(), reg.r.cols());
        koopman::blas::syrkLower(Op::Transpose, reg.r, gram, 0.0);
        koopman::Matrix cross(reg.r.cols(), reg.t.cols());
        koopman::blas::gemm(Op::Transpose, reg.r, Op::None, reg.t, cross);
        const koopman::Matrix w = koopman::solveGram(gram, cross, 0.0);
        benchmark::DoNotOptimize(w.data());
    }
    state.counters["K"] = k;
    state.counters["N"] = n;
    state.counters["bound+cross_s"] = kwbench::gramFormBoundSeconds(k, n, t);
}
BENCHMARK(BM_LeastSquaresGramRoute)->DenseRange(3, 4)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_LeastSquaresDenseCod(benchmark::State& state) {
    const Regression reg = klmRegression(int(state.range(0)));
    for (auto _ : state) {
        const koopman::Matrix w = reg.r.completeOrthogonalDecomposition().solve(reg.t);
        benchmark::DoNotOptimize(w.data());
    }
    state.counters["K"] = double(reg.r.rows());
    state.counters["N"] = double(reg.r.cols());
}
BENCHMARK(BM_LeastSquaresDenseCod)->DenseRange(3, 4)->Unit(benchmark::kMillisecond)->Iterations(1);

} // namespace
