#pragma once
/// @file JobRunner.h
/// @brief Runs fits and sweeps off the GUI thread (through a JobSlot) and hands their
/// outcomes back on the thread that owns the runner (the GUI thread), newest job only.
#include "jobs/JobSlot.h"
#include "koopman/data/Session.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/Sweep.h"

#include <QObject>
#include <QString>

#include <memory>

namespace kw {

class PluginRegistry;

/// @brief One job at a time, with a generation counter: starting a job cancels the previous
/// one, and whatever a cancelled or superseded job still delivers is dropped, so a stale
/// result never reaches the window.
///
/// The worker never touches a widget: it shares the (immutable) session, gets a copy of the
/// request, reports progress through queued calls, and its outcome arrives as a shared_ptr to
/// const.
class JobRunner : public QObject {
    Q_OBJECT
public:
    /// `sweepThreads` = 0: all cores but one (the GUI keeps one for itself).
    explicit JobRunner(const PluginRegistry& registry, int sweepThreads = 0,
                       QObject* parent = nullptr);
    ~JobRunner() override;

    /// Starts a fit on `session` (shared, never copied); returns its generation.
    quint64 startFit(std::shared_ptr<const koopman::Session> session, koopman::FitRequest request);
    /// Starts a sweep; request.jobs is set to the runner's thread count when 0.
    quint64 startSweep(std::shared_ptr<const koopman::Session> session,
                       koopman::SweepRequest request);
    /// Asks the running job to stop. A fit's outcome is dropped (the slot is idle at once); a
    /// sweep stops after its running cells and still delivers the cells it finished
    /// (sweepFinished with SweepResult::cancelled set, then idle).
    void cancel();
    [[nodiscard]] bool isBusy() const { return slot_.isBusy(); }
    /// True between cancel() of a sweep and the delivery of its finished cells.
    [[nodiscard]] bool isStopping() const { return stopping_; }
    /// "fit" or "sweep" (translated) while busy, else "".
    [[nodiscard]] QString busyWith() const { return slot_.isBusy() ? kind_ : QString(); }
    [[nodiscard]] quint64 generation() const { return slot_.generation(); }
    [[nodiscard]] int sweepThreads() const { return sweepThreads_; }
    /// Blocks until every job started so far (cancelled ones too) has returned (tests).
    void waitForDone() { slot_.waitForDone(); }

signals:
    void started(quint64 generation, const QString& what);
    /// A sweep's cells: `done` of `total`, `label` the cell that just finished.
    void progress(quint64 generation, int done, int total, const QString& label);
    /// A sweep's cell started or finished: the cells running now and the share of the
    /// guard's estimated work done (before `progress` when a cell finished).
    void sweepStatus(quint64 generation, std::shared_ptr<const koopman::SweepStatus> status);
    /// A fit's stage ("fit", "scoring", "validation fit", …) and the fraction of it done,
    /// from the engine (rows of the Gram streamed), at most ten times a second.
    void fitProgress(quint64 generation, const QString& stage, double fraction);
    void fitFinished(quint64 generation, std::shared_ptr<const koopman::FitOutcome> outcome);
    void sweepFinished(quint64 generation, std::shared_ptr<const koopman::SweepResult> result);
    void failed(quint64 generation, const QString& message);
    void cancelled(quint64 generation);
    void idle();

private:
    [[nodiscard]] JobSlot::Failure reportFailure();

    const PluginRegistry& registry_;
    int sweepThreads_;
    JobSlot slot_;
    QString kind_; ///< what the current job is, in words: "fit" or "sweep"
    bool sweep_ = false;
    bool stopping_ = false; ///< a sweep was asked to stop and has not delivered yet
};

} // namespace kw

Q_DECLARE_METATYPE(std::shared_ptr<const koopman::FitOutcome>)
Q_DECLARE_METATYPE(std::shared_ptr<const koopman::SweepResult>)
Q_DECLARE_METATYPE(std::shared_ptr<const koopman::SweepStatus>)
