#include "jobs/JobRunner.h"

#include "registry/PluginRegistry.h"

#include <QThread>

#include "koopman/evaluation/FitStatusOf.h"
#include "koopman/models/FitProgress.h"

#include <algorithm>
#include <chrono>

namespace kw {

JobRunner::JobRunner(const PluginRegistry& registry, int sweepThreads, QObject* parent)
    : QObject(parent), registry_(registry),
      sweepThreads_(sweepThreads > 0 ? sweepThreads : std::max(1, QThread::idealThreadCount() - 1)),
      slot_(this) {
    qRegisterMetaType<std::shared_ptr<const koopman::FitOutcome>>();
    qRegisterMetaType<std::shared_ptr<const koopman::SweepResult>>();
    qRegisterMetaType<std::shared_ptr<const koopman::SweepStatus>>();
    connect(&slot_, &JobSlot::finished, this, [this] {
        stopping_ = false;
        emit idle();
    });
}

JobRunner::~JobRunner() = default; // the slot cancels and waits for its workers

JobSlot::Failure JobRunner::reportFailure() {
    return [this](quint64 g, const QString& message) { emit failed(g, message); };
}

void JobRunner::cancel() {
    const quint64 g = slot_.generation();
    if (sweep_ && slot_.isBusy()) {
        // The cells a sweep already finished are work done: stop it, keep them.
        if (stopping_ || !slot_.stop())
            return;
        stopping_ = true;
        emit cancelled(g);
        return; // sweepFinished (cancelled) and idle follow
    }
    if (!slot_.cancel())
        return;
    emit cancelled(g);
    emit idle();
}

quint64 JobRunner::startFit(std::shared_ptr<const koopman::Session> session,
                            koopman::FitRequest request) {
    const koopman::PluginLookup lookup = registry_.lookup();
    const quint64 g = slot_.start(
        [this, session = std::move(session), request = std::move(request),
         lookup](const JobContext& job) -> JobSlot::Delivery {
            // The engine's progress (stage, rows of the Gram), at most ten reports a second
            // so the GUI thread is not flooded.
            // A new stage always passes (a solve has no reports after its start).
            auto last = std::chrono::steady_clock::now() - std::chrono::seconds(1);
            std::string lastStage;
            const koopman::ScopedFitProgress listen(
                [this, job, &last, &lastStage](const std::string& stage, double done,
                                               double total) {
                    const auto now = std::chrono::steady_clock::now();
                    if (now - last < std::chrono::milliseconds(100) && done < total &&
                        stage == lastStage)
                        return;
                    last = now;
                    lastStage = stage;
                    const double fraction = total > 0.0 ? std::clamp(done / total, 0.0, 1.0) : 0.0;
                    const QString text = QString::fromStdString(stage);
                    job.post([this, g = job.generation, fraction, text]() {
                        emit fitProgress(g, text, fraction);
                    });
                });
            auto outcome = std::make_shared<const koopman::FitOutcome>(
                koopman::runFit(*session, request, lookup, nullptr, job.cancel));
            return [this, g = job.generation, outcome]() { emit fitFinished(g, outcome); };
        },
        reportFailure());
    kind_ = tr("fit");
    sweep_ = false;
    stopping_ = false;
    emit started(g, tr("fit"));
    return g;
}

quint64 JobRunner::startSweep(std::shared_ptr<const koopman::Session> session,
                              koopman::SweepRequest request) {
    if (request.jobs <= 0)
        request.jobs = sweepThreads_;
    const koopman::PluginLookup lookup = registry_.lookup();
    const quint64 g = slot_.start(
        [this, session = std::move(session), request = std::move(request),
         lookup](const JobContext& job) -> JobSlot::Delivery {
            auto onStatus = [this, job](const koopman::SweepStatus& status) {
                auto shared = std::make_shared<const koopman::SweepStatus>(status);
                job.post([this, g = job.generation, shared]() {
                    emit sweepStatus(g, shared);
                    if (!shared->finished.empty())
                        emit progress(g, shared->done, shared->total,
                                      QString::fromStdString(shared->finished));
                });
            };
            koopman::SweepResult swept =
                koopman::runSweepWithStatus(*session, request, lookup, onStatus, job.cancel);
            if (swept.cancelled) {
                // A cell the stop interrupted ran but did not finish: only finished cells
                // are results.
                auto& cells = swept.cells;
                cells.erase(std::remove_if(cells.begin(), cells.end(),
                                           [](const koopman::SweepCell& c) {
                                               return c.outcome.status == koopman::FitStatus::Failed &&
                                                      c.outcome.reason == koopman::kCancelledReason;
                                           }),
                            cells.end());
            }
            auto result = std::make_shared<const koopman::SweepResult>(std::move(swept));
            return [this, g = job.generation, result]() { emit sweepFinished(g, result); };
        },
        reportFailure());
    kind_ = tr("sweep");
    sweep_ = true;
    stopping_ = false;
    emit started(g, tr("sweep"));
    return g;
}

} // namespace kw
