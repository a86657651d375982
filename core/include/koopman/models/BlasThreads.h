#pragma once
/// @file BlasThreads.h
/// @brief How many threads the BLAS uses, so that parallel fits share the cores instead of
/// oversubscribing them: a lone fit uses every core, `cells` concurrent fits use
/// cores / cells threads each.

namespace koopman {

/// BLAS threads for each of `cells` concurrent fits on `cores` cores: ⌊cores / cells⌋, at
/// least 1, so that cells × threads ≤ cores whenever cells ≤ cores. Non-positive arguments
/// count as 1.
[[nodiscard]] int blasThreadsPerCell(int cores, int cells);

/// The threads a fit's dense kernels (models/Blas.h) use now: every core unless a
/// ScopedBlasThreads says otherwise. They split a product into tiles fixed by its shape, each
/// a single-threaded OpenBLAS call, so the count changes the speed, never the numbers.
[[nodiscard]] int blasThreads();

/// Sets the BLAS thread count for the scope and restores the previous one when it ends. The
/// count is process-wide: the scope belongs around work that runs every concurrent fit (a
/// sweep's parallel loop), not inside one of them.
class ScopedBlasThreads {
public:
    explicit ScopedBlasThreads(int threads);
    ~ScopedBlasThreads();
    ScopedBlasThreads(const ScopedBlasThreads&) = delete;
    ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;

private:
    int previous_;
};

} // namespace koopman
