#pragma once
// `koopman-cli rig --virtual soft2d --pty --log …` as a child process, for the tests that drive
// the command line against it (record, control --port). Header-only test support.
#include <QProcess>
#include <QString>
#include <QStringList>

namespace kwtest {

struct RigProcess {
    QProcess process;
    QString port; ///< the pty it serves, from its first line
    QString log;
    /// Starts `cli rig --virtual soft2d --pty --log logPath` plus `extra` (e.g. `--speed 20`;
    /// without one the rig runs at real time) and reads the pty's path.
    bool start(const QString& cli, const QString& logPath, const QStringList& extra = {}) {
        log = logPath;
        process.start(cli, QStringList{QStringLiteral("rig"), QStringLiteral("--virtual"),
                                       QStringLiteral("soft2d"), QStringLiteral("--pty"),
                                       QStringLiteral("--log"), logPath} +
                               extra);
        if (!process.waitForStarted(5000))
            return false;
        for (int i = 0; i < 100 && !process.canReadLine(); ++i)
            process.waitForReadyRead(50);
        port = QString::fromLocal8Bit(process.readLine()).trimmed();
        return port.startsWith(QStringLiteral("/dev/"));
    }
    ~RigProcess() {
        if (process.state() != QProcess::NotRunning) {
            process.terminate();
            process.waitForFinished(5000);
        }
    }
};

} // namespace kwtest
