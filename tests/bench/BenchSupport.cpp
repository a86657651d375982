#include "BenchSupport.h"

#include "koopman/models/Blas.h"
#include "koopman/models/MinNormSolver.h"
#include "koopman/rigs/RigSession.h"
#include "registry/PluginRegistry.h"

#include <Eigen/Dense>
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>

namespace kwbench {

namespace {
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point from) {
    return std::chrono::duration<double>(Clock::now() - from).count();
}
} // namespace

const koopman::Session& soft2dSession() {
    static const koopman::Session s =
        koopman::simulateSession(koopman::defaultSimulationPlan("soft2d"));
    return s;
}

const koopman::Session& soft3dSession() {
    static const koopman::Session s =
        koopman::simulateSession(koopman::defaultSimulationPlan("soft3d"));
    return s;
}

const koopman::PluginLookup& plugins() {
    static const auto registry = [] {
        auto r = std::make_unique<kw::PluginRegistry>(QStringList{QStringLiteral(KW_PLUGIN_DIR)});
        r->load();
        return r;
    }();
    static const koopman::PluginLookup lookup = registry->lookup();
    return lookup;
}

const BlasRates& blasRates() {
    static const BlasRates rates = [] {
        using koopman::blas::Op;
        const auto best = [](const auto& run) {
            double fastest = 1e300;
            for (int i = 0; i < 3; ++i) {
                const auto start = Clock::now();
                run();
                fastest = std::min(fastest, seconds(start));
            }
            return fastest;
        };
        BlasRates r;
        const koopman::Index k = 4096, n = 1024, g = 2000;
        const koopman::Matrix block = koopman::Matrix::Random(k, n);
        koopman::Matrix gram = koopman::Matrix::Zero(n, n);
        r.syrk = double(k) * double(n) * double(n) /
                 best([&] { koopman::blas::syrkLower(Op::Transpose, block, gram, 0.0); });
        const koopman::Matrix a = koopman::Matrix::Random(g, g);
        const koopman::Matrix b = koopman::Matrix::Random(g, g);
        koopman::Matrix c(g, g);
        r.gemm = 2.0 * double(g) * double(g) * double(g) /
                 best([&] { koopman::blas::gemm(Op::None, a, Op::None, b, c); });
        benchmark::DoNotOptimize(gram.data());
        benchmark::DoNotOptimize(c.data());
        return r;
    }();
    return rates;
}

double eigenGemmRate() {
    static const double rate = [] {
        const koopman::Index n = 2000;
        const koopman::Matrix a = koopman::Matrix::Random(n, n);
        const koopman::Matrix b = koopman::Matrix::Random(n, n);
        koopman::Matrix c(n, n);
        double best = 1e300;
        for (int i = 0; i < 3; ++i) {
            const auto start = Clock::now();
            c.noalias() = a * b;
            best = std::min(best, seconds(start));
        }
        return 2.0 * double(n) * double(n) * double(n) / best;
    }();
    return rate;
}

double gramSolveSeconds(koopman::Index n, koopman::Index targets) {
    static std::mutex mutex;
    static std::map<std::pair<koopman::Index, koopman::Index>, double> cache;
    const std::lock_guard<std::mutex> lock(mutex);
    const auto key = std::make_pair(n, targets);
    if (const auto it = cache.find(key); it != cache.end())
        return it->second;
    const koopman::Matrix r = koopman::Matrix::Random(2 * n, n);
    const koopman::Matrix gram = r.transpose() * r;
    const koopman::Matrix cross = koopman::Matrix::Random(n, targets);
    const auto start = Clock::now();
    const koopman::Matrix x = koopman::solveGram(gram, cross, 0.0);
    const double s = seconds(start);
    benchmark::DoNotOptimize(x.data());
    return cache[key] = s;
}

double gramFormBoundSeconds(double k, double n, double t) {
    const BlasRates& rates = blasRates();
    return k * n * n / rates.syrk + 2.0 * k * n * t / rates.gemm +
           gramSolveSeconds(koopman::Index(n), koopman::Index(t));
}

} // namespace kwbench
