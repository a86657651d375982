#pragma once
/// @file MachineRate.h
/// @brief The rate the time guard turns a fit's estimated work into seconds: this machine's
/// measured BLAS rate (a short DSYRK/DGEMM calibration, cached per user and keyed by the BLAS
/// library and the CPU) instead of a nominal guess, so that "about 3 min" means 3 minutes.
#include <string>

namespace koopman {

/// The rate assumed when nothing was measured: a conservative 2 GFLOP/s, one core.
constexpr double kNominalFlopsPerSecond = 2e9;

/// @brief A rate in floating-point operations per second, and where it came from.
struct MachineRate {
    double flopsPerSecond = kNominalFlopsPerSecond;
    /// "nominal", "measured" (just now), "cached" (an earlier measurement with the same key)
    /// or "KOOPMAN_FLOPS_RATE" (the environment variable, for scripts and tests).
    std::string source = "nominal";
};

/// What a cached rate is valid for: the BLAS library's build string (version and the CPU
/// kernel it dispatched to), the number of cores and the CPU model. A new OpenBLAS, another
/// machine or a changed core count measures again.
[[nodiscard]] std::string machineRateKey();

/// The smaller of two rates on every core the fits may use, best of three runs each: DSYRK of
/// a 4096 x 1024 block into its Gram (counted K·N², the convention of the fit estimates) and
/// a 1024 x 1024 DGEMM (2n³). About a quarter of a second on a 2-core machine.
[[nodiscard]] double measureFlopsRate();

/// Above this 1-minute load average per core a machine counts as busy: a rate measured then
/// is a fraction of the machine's.
constexpr double kBusyLoadPerCore = 0.5;
/// The rate for this host: KOOPMAN_FLOPS_RATE (flop/s, e.g. "2e9") when set and positive;
/// else the rate cached in `cacheFile` when its key is machineRateKey(); else measured now and
/// written to `cacheFile` with the load it was measured at (folders created; a cache that
/// cannot be written is only not written). A cached rate that was measured busy is measured
/// again once the machine is quiet, and the larger rate kept. An empty `cacheFile` measures
/// without caching. Never throws.
[[nodiscard]] MachineRate machineRate(const std::string& cacheFile);
/// machineRate with the machine's load per core given (`/proc/loadavg`'s 1-minute average over
/// the cores in the other one), so that the busy/quiet rule can be tested.
[[nodiscard]] MachineRate machineRate(const std::string& cacheFile, double loadPerCoreNow);
/// The 1-minute load average per core (`/proc/loadavg`), 0 where it cannot be read.
[[nodiscard]] double loadPerCore();

/// What machineRate would return without measuring: the environment's rate, else the cached
/// one for this machine, else the nominal rate (source "nominal").
[[nodiscard]] MachineRate knownMachineRate(const std::string& cacheFile);

/// Seconds `flops` operations take at `flopsPerSecond` (the nominal rate when it is not
/// positive).
[[nodiscard]] double estimatedSeconds(double flops, double flopsPerSecond = kNominalFlopsPerSecond);

/// "12 s", "about 3 min", "about 2.5 h", "about 4 days": an estimate in words for the GUI.
[[nodiscard]] std::string durationInWords(double seconds);

} // namespace koopman
