#pragma once
/// @file CliRunner.h
/// @brief Runs the built koopman-cli in a QProcess, with a hang detector: the suites that
/// check what the command line prints and returns.
#include <QByteArray>
#include <QProcess>
#include <QProcessEnvironment>
#include <QString>
#include <QStringList>

namespace kwtest {

struct CliRun {
    int exitCode = -1;
    bool crashed = false;  ///< ended by a signal (SIGSEGV, SIGABRT, …)
    bool timedOut = false; ///< still running after the timeout: killed (a hang)
    QString out;
    QString err;
    /// stderr split into lines (without the final empty one).
    [[nodiscard]] QStringList errLines() const {
        QStringList lines = err.split(QLatin1Char('\n'));
        if (!lines.isEmpty() && lines.back().isEmpty())
            lines.pop_back();
        return lines;
    }
};

/// koopman-cli with `arguments` (plus --plugin-dir of the build tree unless `withPlugins`
/// is false). `timeoutMs` only detects a hang; it is no speed test.
inline CliRun runKoopmanCli(QStringList arguments, int timeoutMs = 120000,
                            bool withPlugins = true,
                            const QProcessEnvironment& environment =
                                QProcessEnvironment::systemEnvironment()) {
    if (withPlugins)
        arguments << QStringLiteral("--plugin-dir") << QStringLiteral(KW_PLUGIN_DIR);
    QProcess p;
    p.setProcessEnvironment(environment);
    p.start(QStringLiteral(KW_BIN_DIR) + QStringLiteral("/koopman-cli"), arguments);
    CliRun r;
    if (!p.waitForStarted(30000))
        return r;
    if (!p.waitForFinished(timeoutMs)) {
        r.timedOut = true;
        p.kill();
        p.waitForFinished(10000);
    }
    r.crashed = !r.timedOut && p.exitStatus() == QProcess::CrashExit;
    r.exitCode = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
    r.out = QString::fromUtf8(p.readAllStandardOutput());
    r.err = QString::fromUtf8(p.readAllStandardError());
    return r;
}

} // namespace kwtest
