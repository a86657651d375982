#pragma once
/// @file RecorderThread.h
/// @brief The one owner of a recording's thread: the thread, the Recorder living on it and,
/// through the Recorder, its transport. The CLI, the GUI's serial panel and the tests all
/// record through one of these, so no thread or recorder outlives its owner.
#include "serial/Recorder.h"

#include <QString>
#include <QThread>

#include <memory>

namespace kw::serial {

/// @brief A thread that runs from construction to destruction and holds at most one Recorder.
///
/// launch() creates the Recorder, hands it the transport and moves both onto the thread; the
/// caller then talks to it only through queued calls and its signals. release() — and the
/// destructor — ends a recording still in progress (abort: SAFE sent, the run kept incomplete)
/// and destroys the Recorder and its transport on their own thread before returning; the
/// destructor then stops and joins the thread.
class RecorderThread {
public:
    explicit RecorderThread(const QString& name = QStringLiteral("recorder"));
    ~RecorderThread();
    RecorderThread(const RecorderThread&) = delete;
    RecorderThread& operator=(const RecorderThread&) = delete;

    /// Releases the previous Recorder, then creates one for `plan` over `transport`, living on
    /// the thread. Throws std::invalid_argument for a null transport.
    Recorder* launch(RecordingPlan plan, std::unique_ptr<ByteTransport> transport);
    /// Ends (with `reason`, if still running) and destroys the current Recorder. Blocks until
    /// it is gone. Never call it from the recorder's own thread.
    void release(const QString& reason = QStringLiteral("closed"));
    /// The current Recorder (lives on the thread), or null.
    [[nodiscard]] Recorder* recorder() const { return recorder_; }
    [[nodiscard]] QThread* thread() { return &thread_; }

private:
    QThread thread_;
    std::unique_ptr<QObject> context_; ///< lives on thread_: where release() runs its work
    Recorder* recorder_ = nullptr;
};

} // namespace kw::serial
