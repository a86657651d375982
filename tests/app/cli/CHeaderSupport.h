#pragma once
/// @file CHeaderSupport.h
/// @brief What the C-header suites share: a model fitted and saved by the built koopman-cli,
/// exported with --c-header, and a C compiler run on a driver that includes the header.
#include "CliRunner.h"

#include <QFile>
#include <QProcess>
#include <QStandardPaths>
#include <QString>
#include <QStringList>

#include <filesystem>

namespace kwtest {

/// resources/demo-session of the source tree (one input, one output, 600 + 200 samples).
inline QString demoSession() {
    return QString::fromStdString(
        (std::filesystem::path(KW_SOURCE_DIR) / "resources" / "demo-session").string());
}

/// Fits with the `fit` arguments (--model, --basis, --degree, --delays, …) on `session` into
/// `dir`/MODEL.json and exports `dir`/model.h; an empty string on success, else what failed.
inline QString fitAndExport(const QStringList& arguments, const QString& session,
                            const QString& dir) {
    const QString model = dir + QStringLiteral("/MODEL.json");
    const CliRun fit = runKoopmanCli(QStringList{QStringLiteral("fit"), session} + arguments +
                                         QStringList{QStringLiteral("--save"), model},
                                     600000);
    if (fit.exitCode != 0)
        return QStringLiteral("fit failed: ") + fit.err;
    const CliRun ex = runKoopmanCli({QStringLiteral("export"), model, QStringLiteral("--c-header"),
                                     dir + QStringLiteral("/model.h")});
    if (ex.exitCode != 0)
        return QStringLiteral("export failed: ") + ex.err;
    return {};
}

/// Runs `program` with `arguments` (stdin from `input` when given); the exit code, or -1
/// when it did not start or finish. stdout and stderr go to `out` and `err`.
inline int runTool(const QString& program, const QStringList& arguments, QString* out, QString* err,
                   const QByteArray& input = {}, int timeoutMs = 120000) {
    QProcess p;
    p.start(program, arguments);
    if (!p.waitForStarted(30000))
        return -1;
    if (!input.isEmpty())
        p.write(input);
    p.closeWriteChannel();
    if (!p.waitForFinished(timeoutMs)) {
        p.kill();
        p.waitForFinished(5000);
        return -1;
    }
    if (out)
        *out = QString::fromUtf8(p.readAllStandardOutput());
    if (err)
        *err = QString::fromUtf8(p.readAllStandardError());
    return p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
}

inline bool writeText(const QString& file, const QByteArray& text) {
    QFile f(file);
    return f.open(QIODevice::WriteOnly | QIODevice::Truncate) && f.write(text) == text.size();
}

} // namespace kwtest
