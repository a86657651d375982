#pragma once
#include "koopman/evaluation/Sweep.h"

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

namespace kw {

/// @brief The progress line of a running sweep: the cells running now (not the last one
/// finished), the share of the guard's estimated work done, the time elapsed and an
/// estimate of the time left. The line is redrawn every second, so the clock moves while a
/// large cell runs.
class SweepFeedback : public QObject {
    Q_OBJECT
public:
    explicit SweepFeedback(QObject* parent = nullptr);

    /// A sweep started: the clock starts, nothing is known of its cells yet.
    void start();
    /// A cell started or finished.
    void update(const koopman::SweepStatus& status);
    /// The sweep ended (finished, cancelled or failed): the clock stops.
    void stop();
    [[nodiscard]] bool isRunning() const { return timer_.isActive(); }
    /// The share of the estimated work done, in [0, 1].
    [[nodiscard]] double fraction() const { return status_.fraction(); }
    [[nodiscard]] QString text() const;
    [[nodiscard]] const koopman::SweepStatus& status() const { return status_; }

    /// "Sweep: 3 of 12 cells, 41 % of the estimated work · running monomial/linear degree=3
    /// d=1 and 1 more · 1 min 12 s elapsed, about 2 min left".
    [[nodiscard]] static QString describe(const koopman::SweepStatus& status,
                                          double elapsedSeconds);
    /// "40 s", "2 min 05 s", "1 h 12 min".
    [[nodiscard]] static QString clockText(double seconds);

signals:
    /// The line and the fraction changed (a cell's event or the clock's tick).
    void changed(const QString& text, double fraction);

private:
    QElapsedTimer clock_;
    QTimer timer_;
    koopman::SweepStatus status_;
};

} // namespace kw
