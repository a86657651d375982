// The one threading idiom for jobs: a JobSlot runs work off the GUI thread and delivers on
// it; a second job supersedes the first (whose result is dropped); cancel stops a job and
// drops it; a job that throws reports its message; stale progress is dropped too. Workers
// are driven by latches, never by timing.
#include "jobs/JobSlot.h"

#include <QCoreApplication>
#include <QSignalSpy>
#include <QThread>
#include <QtTest>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>

namespace {

/// A one-shot gate a worker waits on until the test opens it.
class Gate {
public:
    void open() {
        std::lock_guard<std::mutex> lock(mutex_);
        open_ = true;
        cv_.notify_all();
    }
    void wait() {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [this] { return open_; });
    }

private:
    std::mutex mutex_;
    std::condition_variable cv_;
    bool open_ = false;
};

/// Runs the events queued for the slot (deliveries of workers that already returned).
void flushDeliveries() {
    QCoreApplication::sendPostedEvents();
    QCoreApplication::processEvents();
}

} // namespace

class JobSlotTest : public QObject {
    Q_OBJECT

private slots:
    void resultArrivesOnTheGuiThread() {
        kw::JobSlot slot;
        QThread* gui = QThread::currentThread();
        QThread* worker = nullptr;
        QThread* delivered = nullptr;
        int result = 0;
        QSignalSpy finished(&slot, &kw::JobSlot::finished);
        const quint64 g = slot.start([&](const kw::JobContext&) -> kw::JobSlot::Delivery {
            worker = QThread::currentThread();
            const int value = 6 * 7;
            return [&, value] {
                delivered = QThread::currentThread();
                result = value;
            };
        });
        QVERIFY(slot.isBusy());
        QVERIFY(finished.wait(30000));
        QCOMPARE(finished.first().first().toULongLong(), g);
        QCOMPARE(result, 42);
        QVERIFY(worker && worker != gui);
        QCOMPARE(delivered, gui);
        QVERIFY(!slot.isBusy());
    }

    void aSecondJobSupersedesTheFirst() {
        kw::JobSlot slot;
        Gate firstMayReturn;
        std::atomic<bool> firstSawCancel{false};
        QStringList delivered;
        QSignalSpy finished(&slot, &kw::JobSlot::finished);
        const quint64 first = slot.start([&](const kw::JobContext& job) -> kw::JobSlot::Delivery {
            firstMayReturn.wait();
            firstSawCancel = job.cancelled();
            return [&] { delivered << "first"; };
        });
        const quint64 second = slot.start([&](const kw::JobContext&) -> kw::JobSlot::Delivery {
            return [&] { delivered << "second"; };
        });
        QVERIFY(second > first);
        QCOMPARE(slot.generation(), second);
        QVERIFY(finished.wait(30000)); // the second job runs while the first still waits
        QCOMPARE(delivered, QStringList{"second"});
        firstMayReturn.open();
        slot.waitForDone();
        flushDeliveries();
        QVERIFY(firstSawCancel);                    // it was told to stop
        QCOMPARE(delivered, QStringList{"second"}); // and what it made was dropped
        QCOMPARE(finished.count(), 1);
    }

    void cancelStopsTheJobAndDropsItsResult() {
        kw::JobSlot slot;
        std::atomic<bool> running{false};
        bool delivered = false;
        bool failed = false;
        QSignalSpy finished(&slot, &kw::JobSlot::finished);
        const quint64 g = slot.start(
            [&](const kw::JobContext& job) -> kw::JobSlot::Delivery {
                running = true;
                while (!job.cancelled()) // a long fit checks its flag between blocks
                    QThread::yieldCurrentThread();
                throw std::runtime_error("stopped"); // what a cancelled core call may do
            },
            [&](quint64, const QString&) { failed = true; });
        QTRY_VERIFY_WITH_TIMEOUT(running, 30000);
        QVERIFY(slot.cancel());
        QVERIFY(!slot.isBusy());
        QVERIFY(slot.generation() != g); // the cancelled generation is stale
        slot.waitForDone();              // returns only because the worker saw the flag
        flushDeliveries();
        QVERIFY(!delivered);
        QVERIFY(!failed);
        QCOMPARE(finished.count(), 0);
        QVERIFY(!slot.cancel()); // nothing left to cancel
    }

    void stopDeliversWhatTheJobReturned() {
        // stop(): the job sees its flag, and what it returns after still arrives.
        kw::JobSlot slot;
        std::atomic<bool> running{false};
        QString delivered;
        QSignalSpy finished(&slot, &kw::JobSlot::finished);
        const quint64 g = slot.start([&](const kw::JobContext& job) -> kw::JobSlot::Delivery {
            running = true;
            while (!job.cancelled())
                QThread::yieldCurrentThread();
            return [&delivered] { delivered = QStringLiteral("partial"); };
        });
        QTRY_VERIFY_WITH_TIMEOUT(running, 30000);
        QVERIFY(slot.stop());
        QVERIFY(slot.isBusy()); // until the partial result is in
        QCOMPARE(slot.generation(), g);
        QVERIFY(finished.wait(30000));
        QCOMPARE(delivered, QStringLiteral("partial"));
        QVERIFY(!slot.isBusy());
        QVERIFY(!slot.stop());
    }

    void aThrowingJobReportsItsMessage() {
        kw::JobSlot slot;
        QString message;
        quint64 failedGeneration = 0;
        QThread* where = nullptr;
        QSignalSpy finished(&slot, &kw::JobSlot::finished);
        const quint64 g = slot.start(
            [](const kw::JobContext&) -> kw::JobSlot::Delivery {
                throw std::runtime_error("fit: --ridge is negative");
            },
            [&](quint64 generation, const QString& m) {
                failedGeneration = generation;
                message = m;
                where = QThread::currentThread();
            });
        QVERIFY(finished.wait(30000));
        QCOMPARE(failedGeneration, g);
        QCOMPARE(message, QStringLiteral("fit: --ridge is negative"));
        QCOMPARE(where, QThread::currentThread());
    }

    void progressOfASupersededJobIsDropped() {
        kw::JobSlot slot;
        Gate firstMayPost;
        Gate firstPosted;
        QStringList seen;
        QSignalSpy finished(&slot, &kw::JobSlot::finished);
        slot.start([&](const kw::JobContext& job) -> kw::JobSlot::Delivery {
            firstMayPost.wait();
            job.post([&] { seen << "stale progress"; });
            firstPosted.open();
            return {};
        });
        slot.start([&](const kw::JobContext& job) -> kw::JobSlot::Delivery {
            job.post([&] { seen << "progress"; });
            return [&] { seen << "done"; };
        });
        QVERIFY(finished.wait(30000));
        firstMayPost.open();
        firstPosted.wait();
        slot.waitForDone();
        flushDeliveries();
        QCOMPARE(seen, (QStringList{"progress", "done"}));
    }
};

QTEST_GUILESS_MAIN(JobSlotTest)
#include "JobSlotTest.moc"
