#pragma once
/// @file BenchSupport.h
/// @brief What the benchmarks share: the paper-shaped virtual sessions, the build tree's
/// plugins, and the machine's calibrated DSYRK/DGEMM rates that the fit bounds use.
#include "koopman/data/Session.h"
#include "koopman/evaluation/FitRunner.h"

namespace kwbench {

/// soft2d: 11,460 samples, 1 input, 1 output, split at 10,000 (made once, then cached).
const koopman::Session& soft2dSession();
/// soft3d: 13,955 samples, 3 inputs, 2 outputs, split at 12,000.
const koopman::Session& soft3dSession();

/// Plugins of the build tree (KW_PLUGIN_DIR), loaded once.
const koopman::PluginLookup& plugins();

/// Flop/s of the BLAS the fits use, on every core, best of three, measured once: DSYRK of a
/// 4096 x 1024 block into its 1024 x 1024 Gram (counted as K·N² flops, the convention of the
/// fit bound) and a 2000 x 2000 DGEMM (2n³ flops).
struct BlasRates {
    double syrk = 0.0;
    double gemm = 0.0;
};
const BlasRates& blasRates();

/// Flop/s of Eigen's own dense 2000 x 2000 product (2n³ flops, single-threaded, SSE2), best of
/// three, measured once: the rate the fits ran at before they used the BLAS.
double eigenGemmRate();

/// Seconds of solveGram (the min-norm eigen solve) on an n x n Gram with `targets` columns,
/// measured once per n.
double gramSolveSeconds(koopman::Index n, koopman::Index targets);

/// The Gram form's arithmetic bound of a fit with K pairs, N regressors and t targets:
/// K·N²/syrk (the Gram) + 2·K·N·t/gemm (the cross product) + the measured solve.
double gramFormBoundSeconds(double k, double n, double t);

} // namespace kwbench
