#pragma once
/// @file JobSlot.h
/// @brief The one idiom for work off the GUI thread: a slot that runs the newest job on a
/// thread pool, with a generation counter and a cancel flag, and hands what the job produced
/// back on the slot's own thread. Fits, sweeps (JobRunner) and the Plots panel's trace
/// simulation all run through one of these.
#include <QObject>
#include <QString>
#include <QThreadPool>

#include <atomic>
#include <functional>
#include <memory>

namespace kw {

class JobSlot;

/// @brief What a job's work sees on its worker thread.
struct JobContext {
    quint64 generation = 0;
    const std::atomic<bool>* cancel = nullptr; ///< set when the job is cancelled or superseded;
                                               ///< pass it to long core calls (a CancelFlag)
    JobSlot* slot = nullptr;

    [[nodiscard]] bool cancelled() const { return cancel->load(); }
    /// Runs `f` on the slot's thread, unless a newer job has started or this one was
    /// cancelled by then (progress reports).
    void post(std::function<void()> f) const;
};

/// @brief One job at a time: start() cancels the previous job and supersedes it, and whatever
/// a cancelled or superseded job still delivers is dropped, so a stale result never reaches
/// the window.
///
/// The work runs on the slot's own QThreadPool and never touches a widget. It returns a
/// Delivery — a function run on the slot's thread (the GUI thread) if the job is still the
/// current one when it arrives; a job that throws gets its Failure called there instead.
/// A superseded job finishes its current block or cell on its own (the GUI thread never waits
/// for it); the destructor cancels and waits for every job still running.
class JobSlot : public QObject {
    Q_OBJECT
public:
    using Delivery = std::function<void()>;
    using Work = std::function<Delivery(const JobContext&)>;
    using Failure = std::function<void(quint64 generation, const QString& message)>;

    explicit JobSlot(QObject* parent = nullptr);
    ~JobSlot() override;

    /// Starts `work` on the pool, cancelling the previous job; returns the new generation.
    quint64 start(Work work, Failure failure = {});
    /// Cancels the current job (its outcome is dropped) and makes its generation stale.
    /// Returns false when no job was running.
    bool cancel();
    /// Asks the current job to stop (its cancel flag is set) but still delivers what it
    /// returns: a sweep stopped this way hands back the cells it finished. The slot stays
    /// busy until that delivery. Returns false when no job was running.
    bool stop();
    [[nodiscard]] bool isBusy() const { return busy_; }
    /// The current job's generation (stale after cancel()).
    [[nodiscard]] quint64 generation() const { return generation_; }
    /// Blocks until every job started so far has returned (tests, shutdown).
    void waitForDone();

signals:
    /// The current job's delivery (or failure) has run; the slot is idle.
    void finished(quint64 generation);

private:
    friend struct JobContext;
    void post(quint64 generation, std::function<void()> f);

    QThreadPool pool_;
    quint64 generation_ = 0;
    bool busy_ = false;
    std::shared_ptr<std::atomic<bool>> cancel_;
    std::shared_ptr<std::atomic<bool>> keep_; ///< set by stop(): deliver despite the flag
};

} // namespace kw
