#pragma once
/// @file HostMachineRate.h
/// @brief This host's fit rate for the time guard (koopman::machineRate), measured once per
/// user and kept in the user's cache folder, so every `fit`, `sweep` and GUI estimate uses
/// the same number without measuring again.
#include "koopman/evaluation/MachineRate.h"

#include <QString>

#include <optional>

namespace kw {

/// <GenericCacheLocation>/koopman-workbench/machine-rate.json (XDG_CACHE_HOME or ~/.cache).
[[nodiscard]] QString machineRateCacheFile();

/// The rate, measured at most once per process (about a quarter of a second the first
/// time on a machine, nothing after: the cache file). Thread-safe; blocks while measuring,
/// so the GUI calls it from a job, not from its own thread.
[[nodiscard]] koopman::MachineRate hostMachineRate();

/// The rate if it is known without measuring (this process measured it, the environment
/// sets it, or the cache file holds one for this machine); nullopt otherwise.
[[nodiscard]] std::optional<koopman::MachineRate> knownHostMachineRate();

} // namespace kw
