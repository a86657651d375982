#include "jobs/JobSlot.h"

#include <QMetaObject>
#include <QThread>

#include <algorithm>
#include <exception>

namespace kw {

void JobContext::post(std::function<void()> f) const {
    if (!cancelled())
        slot->post(generation, std::move(f));
}

JobSlot::JobSlot(QObject* parent) : QObject(parent) {
    // Superseded jobs keep a thread until they notice the cancel flag, so the pool has room
    // for a few of them beside the current one: a new job never queues behind an old one.
    pool_.setMaxThreadCount(std::max(4, QThread::idealThreadCount()));
}

JobSlot::~JobSlot() {
    if (cancel_)
        cancel_->store(true);
    // The workers post to this object: they must all have returned before it goes away.
    pool_.waitForDone();
}

void JobSlot::waitForDone() {
    pool_.waitForDone();
}

void JobSlot::post(quint64 generation, std::function<void()> f) {
    // Queued onto this object's thread; dropped when a newer job started or this one was
    // cancelled meanwhile (both change generation_, which only this thread touches).
    QMetaObject::invokeMethod(
        this,
        [this, generation, f = std::move(f)]() {
            if (generation == generation_)
                f();
        },
        Qt::QueuedConnection);
}

quint64 JobSlot::start(Work work, Failure failure) {
    if (cancel_)
        cancel_->store(true); // the previous job stops at its next check
    cancel_ = std::make_shared<std::atomic<bool>>(false);
    keep_ = std::make_shared<std::atomic<bool>>(false);
    const quint64 g = ++generation_;
    busy_ = true;
    pool_.start([this, g, flag = cancel_, keep = keep_, work = std::move(work), failure = std::move(failure)]() {
        const JobContext job{g, flag.get(), this};
        Delivery delivery;
        try {
            delivery = work(job);
        } catch (const std::exception& e) {
            const QString message = QString::fromStdString(e.what());
            delivery = [failure, g, message]() {
                if (failure)
                    failure(g, message);
            };
        } catch (...) {
            delivery = [failure, g]() {
                if (failure)
                    failure(g, tr("unknown error in a worker thread"));
            };
        }
        if (flag->load() && !keep->load())
            return; // cancelled or superseded: nothing it made is wanted
        post(g, [this, g, delivery = std::move(delivery)]() {
            busy_ = false;
            if (delivery)
                delivery();
            emit finished(g);
        });
    });
    return g;
}

bool JobSlot::stop() {
    if (!busy_ || !cancel_)
        return false;
    // The order matters: the worker reads the flag, then keep.
    keep_->store(true);
    cancel_->store(true);
    return true;
}

bool JobSlot::cancel() {
    if (!busy_ || !cancel_)
        return false;
    cancel_->store(true);
    ++generation_; // whatever the cancelled job still delivers is now stale
    busy_ = false;
    return true;
}

} // namespace kw
