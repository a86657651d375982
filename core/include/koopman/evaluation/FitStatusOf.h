#pragma once
/// @file FitStatusOf.h
/// @brief The one mapping from an exception that stopped a fit to the fit's status and
/// reason, used by runFit (the fit and its guard), the validation fit and every sweep cell,
/// so that the same failure reads the same wherever it happens (docs/method-notes.md,
/// "Status of an exception").
#include "koopman/evaluation/Score.h"
#include "koopman/models/Model.h"

#include <exception>
#include <string>

namespace koopman {

/// The reason every cancelled fit reports, whatever stopped it on the way out.
inline constexpr const char* kCancelledReason = "cancelled";
/// The reason of a fit that ran out of memory although the guard let it run.
inline constexpr const char* kOutOfMemoryReason = "out of memory while fitting";

/// `error` (non-null) as a status, with `reason` set to the one line to report:
///   cancel raised, or CancelledError      -> Failed,  "cancelled"
///   RefusedError                          -> Refused, its message
///   std::bad_alloc                        -> Failed,  "out of memory while fitting"
///   InputError, NumericalError, any other
///   std::exception                        -> Failed,  its message
///   anything else                         -> Failed,  "unknown error (not a std::exception)"
/// Never returns Ok or Diverged, never throws.
[[nodiscard]] FitStatus statusOf(std::exception_ptr error, std::string& reason,
                                 CancelFlag cancel = nullptr) noexcept;

} // namespace koopman
