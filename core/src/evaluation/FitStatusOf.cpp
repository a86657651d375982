#include "koopman/evaluation/FitStatusOf.h"

#include "koopman/Error.h"

#include <new>

namespace koopman {

FitStatus statusOf(std::exception_ptr error, std::string& reason, CancelFlag cancel) noexcept {
    // A fit the user stopped fails as "cancelled" whatever it threw on its way out (a solver
    // interrupted mid-block may well report something else first).
    if (cancel && cancel->load()) {
        reason = kCancelledReason;
        return FitStatus::Failed;
    }
    try {
        std::rethrow_exception(error);
    } catch (const CancelledError&) {
        reason = kCancelledReason;
        return FitStatus::Failed;
    } catch (const RefusedError& e) {
        // The engine declined the fit (the guard, a basis over its function cap): it never ran.
        reason = e.what();
        return FitStatus::Refused;
    } catch (const std::bad_alloc&) {
        // The guard let it run and it did not fit after all: it ran and failed.
        reason = kOutOfMemoryReason;
        return FitStatus::Failed;
    } catch (const std::exception& e) {
        reason = e.what();
        return FitStatus::Failed;
    } catch (...) {
        reason = "unknown error (not a std::exception)";
        return FitStatus::Failed;
    }
}

} // namespace koopman
