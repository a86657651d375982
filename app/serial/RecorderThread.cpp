#include "serial/RecorderThread.h"

#include <stdexcept>

namespace kw::serial {

RecorderThread::RecorderThread(const QString& name) : context_(std::make_unique<QObject>()) {
    thread_.setObjectName(name);
    context_->moveToThread(&thread_);
    thread_.start();
}

RecorderThread::~RecorderThread() {
    release();
    thread_.quit();
    thread_.wait();
    // context_ is destroyed after its thread has finished: nothing runs on it any more.
}

Recorder* RecorderThread::launch(RecordingPlan plan, std::unique_ptr<ByteTransport> transport) {
    if (!transport)
        throw std::invalid_argument("RecorderThread::launch: no transport");
    release();
    recorder_ = new Recorder(std::move(plan), std::move(transport));
    recorder_->moveToThread(&thread_); // with its timers and its transport (its children)
    return recorder_;
}

void RecorderThread::release(const QString& reason) {
    if (!recorder_)
        return;
    Recorder* recorder = recorder_;
    recorder_ = nullptr;
    // Destroyed on its own thread, where its port and timers live; run through a context
    // object rather than the recorder itself, which must not be deleted inside its own event.
    QMetaObject::invokeMethod(
        context_.get(),
        [recorder, reason] {
            recorder->abort(reason); // a no-op once the run has finished
            delete recorder;
        },
        Qt::BlockingQueuedConnection);
}

} // namespace kw::serial
