#pragma once
/// @file FitProgress.h
/// @brief Progress of a long fit as the engine sees it (rows of the Gram streamed, stages
/// begun), heard by whoever runs the fit: the CLI's progress line, the GUI's progress bar.
///
/// A fit runs on one thread (its BLAS tiles run on others, but the row loop does not), so the
/// listener is installed on that thread for the scope of the fit instead of being threaded
/// through every Model::fit signature. Without a listener, reporting costs a thread-local
/// read.
#include <functional>
#include <string>

namespace koopman {

/// `stage` ("validation fit", "fit", "scoring"), and how far into it: done of total units
/// (rows, pairs or parts; only done / total means anything outside the stage).
using FitProgressSink = std::function<void(const std::string& stage, double done, double total)>;

/// Installs `sink` for fits run on this thread until the scope ends (the previous sink is
/// restored then, so scopes nest).
class ScopedFitProgress {
public:
    explicit ScopedFitProgress(FitProgressSink sink);
    ~ScopedFitProgress();
    ScopedFitProgress(const ScopedFitProgress&) = delete;
    ScopedFitProgress& operator=(const ScopedFitProgress&) = delete;

private:
    FitProgressSink previous_;
};

/// Names the stage that later reports belong to until the scope ends, and reports its start
/// (0 of 1), so that a stage without row-level reports (a solve, the scoring) still shows.
class FitProgressStage {
public:
    explicit FitProgressStage(std::string name);
    ~FitProgressStage();
    FitProgressStage(const FitProgressStage&) = delete;
    FitProgressStage& operator=(const FitProgressStage&) = delete;

private:
    std::string previous_;
};

/// Tells this thread's listener, if any, that `done` of `total` units of the current stage
/// are done. Never throws: a listener that throws is not heard from again in this scope.
void reportFitProgress(double done, double total);

} // namespace koopman
