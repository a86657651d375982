#pragma once
/// @file TerminationSignals.h
/// @brief SIGINT, SIGTERM and SIGHUP as a Qt signal, so that a command line tool can leave the
/// rig in its safe state and its run on record before it exits (self-pipe, QSocketNotifier).
#include <QObject>

class QSocketNotifier;

namespace kw::serial {

/// @brief While one exists, SIGINT, SIGTERM and SIGHUP (the terminal closed, an ssh session
/// dropped) emit requested() on its thread instead of killing the process. One at a time.
class TerminationSignals : public QObject {
    Q_OBJECT
public:
    explicit TerminationSignals(QObject* parent = nullptr);
    ~TerminationSignals() override;

signals:
    /// The signal number that arrived (SIGINT, SIGTERM or SIGHUP).
    void requested(int signalNumber);

public:
    /// "interrupted (SIGINT)", "terminated (SIGTERM)", "hung up (SIGHUP)": the reason a run
    /// ended by `signalNumber` is given.
    [[nodiscard]] static QString describe(int signalNumber);

private:
    QSocketNotifier* notifier_ = nullptr;
};

} // namespace kw::serial
