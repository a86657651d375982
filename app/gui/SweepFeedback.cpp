#include "gui/SweepFeedback.h"

#include "koopman/evaluation/MachineRate.h"

#include <cmath>

namespace kw {

SweepFeedback::SweepFeedback(QObject* parent) : QObject(parent) {
    timer_.setInterval(1000);
    connect(&timer_, &QTimer::timeout, this, [this] { emit changed(text(), fraction()); });
}

void SweepFeedback::start() {
    status_ = {};
    clock_.start();
    timer_.start();
    emit changed(text(), fraction());
}

void SweepFeedback::update(const koopman::SweepStatus& status) {
    status_ = status;
    emit changed(text(), fraction());
}

void SweepFeedback::stop() {
    timer_.stop();
}

QString SweepFeedback::text() const {
    return describe(status_, clock_.isValid() ? double(clock_.elapsed()) / 1000.0 : 0.0);
}

QString SweepFeedback::clockText(double seconds) {
    const long long s = std::llround(std::max(0.0, seconds));
    if (s < 60)
        return tr("%1 s").arg(s);
    if (s < 3600)
        return tr("%1 min %2 s").arg(s / 60).arg(s % 60, 2, 10, QLatin1Char('0'));
    return tr("%1 h %2 min").arg(s / 3600).arg((s % 3600) / 60, 2, 10, QLatin1Char('0'));
}

QString SweepFeedback::describe(const koopman::SweepStatus& status, double elapsedSeconds) {
    if (status.total == 0)
        return tr("Sweep: planning the cells · %1 elapsed").arg(clockText(elapsedSeconds));
    const double f = status.fraction();
    QString line = tr("Sweep: %1 of %2 cells, %3 % of the estimated work")
                       .arg(status.done)
                       .arg(status.total)
                       .arg(int(std::floor(100.0 * f)));
    if (!status.running.empty()) {
        const QString first = QString::fromStdString(status.running.front());
        const int more = int(status.running.size()) - 1;
        line += more > 0 ? tr(" · running %1 and %2 more").arg(first).arg(more)
                         : tr(" · running %1").arg(first);
    }
    line += tr(" · %1 elapsed").arg(clockText(elapsedSeconds));
    // The time left at the pace so far, measured in estimated work (not in cells): a
    // large cell finished counts for what it cost.
    if (f > 0.0 && f < 1.0)
        line += tr(", %1 left")
                    .arg(QString::fromStdString(
                        koopman::durationInWords(elapsedSeconds * (1.0 - f) / f)));
    return line;
}

} // namespace kw
