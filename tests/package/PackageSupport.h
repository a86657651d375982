#pragma once
/// @file PackageSupport.h
/// @brief What the package suites share: running a tool of the machine (cpack, dpkg-deb,
/// cmake) or an installed binary, and an environment that hides the build tree from it.
#include <QByteArray>
#include <QDir>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QProcessEnvironment>
#include <QStandardPaths>
#include <QString>
#include <QStringList>

namespace kwpackage {

struct Run {
    int exitCode = -1; ///< -1 when it did not start, crashed or hung
    QString out;
    QString err;
    /// "program args: exit N; stderr" for a failure message.
    QString describe;
};

/// Runs `program` with `arguments`; `timeoutMs` only detects a hang (the process is killed).
inline Run run(const QString& program, const QStringList& arguments,
               const QProcessEnvironment& environment = QProcessEnvironment::systemEnvironment(),
               int timeoutMs = 600000, const QString& workingDir = {}) {
    QProcess p;
    p.setProcessEnvironment(environment);
    if (!workingDir.isEmpty())
        p.setWorkingDirectory(workingDir);
    p.start(program, arguments);
    Run r;
    const bool started = p.waitForStarted(30000);
    if (started && !p.waitForFinished(timeoutMs)) {
        p.kill();
        p.waitForFinished(10000);
        r.err = QStringLiteral("(killed after %1 ms) ").arg(timeoutMs);
    } else if (started && p.exitStatus() == QProcess::NormalExit) {
        r.exitCode = p.exitCode();
    }
    r.out = QString::fromUtf8(p.readAllStandardOutput());
    r.err += QString::fromUtf8(p.readAllStandardError());
    r.describe = QStringLiteral("%1 %2: exit %3; stdout tail: %4; stderr: %5")
                     .arg(program, arguments.join(QLatin1Char(' ')))
                     .arg(r.exitCode)
                     .arg(r.out.right(1500), r.err.right(3000));
    return r;
}

/// The environment of an installed binary: no library path, no extra plugin folder, no
/// display (the GUI runs offscreen), so that it finds its libraries and plugins by itself.
inline QProcessEnvironment installedEnvironment() {
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.remove(QStringLiteral("LD_LIBRARY_PATH"));
    env.remove(QStringLiteral("KOOPMAN_PLUGIN_PATH"));
    env.remove(QStringLiteral("QT_PLUGIN_PATH"));
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    return env;
}

/// A tool of the machine by name, or empty.
inline QString tool(const QString& name) {
    return QStandardPaths::findExecutable(name);
}

/// The JSON object a --json command printed (empty when it is not one).
inline QJsonObject jsonObject(const QString& text) {
    return QJsonDocument::fromJson(text.toUtf8()).object();
}

/// C(n, k) for small arguments (the closed-form basis sizes the suites check).
inline long long binomial(int n, int k) {
    long long c = 1;
    for (int i = 1; i <= k; ++i)
        c = c * (n - k + i) / i;
    return c;
}

} // namespace kwpackage
