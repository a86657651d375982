#include "koopman/models/FitProgress.h"

#include <utility>

namespace koopman {

namespace {

thread_local FitProgressSink currentSink;
thread_local std::string currentStage = "fit";

} // namespace

ScopedFitProgress::ScopedFitProgress(FitProgressSink sink)
    : previous_(std::exchange(currentSink, std::move(sink))) {}

ScopedFitProgress::~ScopedFitProgress() {
    currentSink = std::move(previous_);
}

FitProgressStage::FitProgressStage(std::string name)
    : previous_(std::exchange(currentStage, std::move(name))) {
    reportFitProgress(0.0, 1.0);
}

FitProgressStage::~FitProgressStage() {
    currentStage = std::move(previous_);
}

void reportFitProgress(double done, double total) {
    if (!currentSink)
        return;
    try {
        currentSink(currentStage, done, total);
    } catch (...) {
        currentSink = nullptr; // progress is a courtesy: it never stops a fit
    }
}

} // namespace koopman
