#pragma once
// Runs a VirtualRigServer and a Recorder on threads of their own, as the CLI and the GUI do,
// and reads back the rig's log. Header-only test support of tests/app/serial.
#include "serial/Recorder.h"
#include "serial/RecorderThread.h"
#include "serial/SerialPortTransport.h"
#include "serial/VirtualRigServer.h"

#include "koopman/protocol/FrameParser.h"

#include <QCoreApplication>
#include <QFile>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QThread>
#include <QtTest>

#include <memory>
#include <string>
#include <vector>

namespace kwtest {

/// A serial test's own world: Qt's test paths, its own settings (cleared, so no port or
/// folder remembered by another test is preselected) and its own folder of virtual rigs.
inline void isolateSerialTest(const QTemporaryDir& rigDir) {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("koopman-workbench-test"));
    QSettings().clear();
    qputenv("KOOPMAN_RIG_DIR", rigDir.path().toLocal8Bit());
}

/// One line of the rig's log: its tag and, for a valid line, the parsed message.
struct LogEntry {
    std::string tag;
    std::string line;
    std::optional<koopman::protocol::Message> message;
};

inline std::vector<LogEntry> readRigLog(const QString& path) {
    std::vector<LogEntry> entries;
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return entries;
    for (const QByteArray& raw : f.readAll().split('\n')) {
        if (raw.isEmpty())
            continue;
        LogEntry e;
        const int space = raw.indexOf(' ');
        e.tag = raw.left(space < 0 ? raw.size() : space).toStdString();
        e.line = space < 0 ? std::string() : raw.mid(space + 1).toStdString();
        koopman::protocol::Rejection why{};
        e.message = koopman::protocol::FrameParser::parseLine(e.line, &why);
        entries.push_back(std::move(e));
    }
    return entries;
}

/// Serves a rig and records from it; everything lives until the harness is destroyed.
class RigHarness {
public:
    explicit RigHarness(kw::serial::VirtualRigOptions options) {
        options.logPath = dir.filePath(QStringLiteral("rig.log"));
        logPath = options.logPath;
        server = std::make_unique<kw::serial::VirtualRigServer>(options);
        server->moveToThread(&serverThread);
        serverThread.start();
        QMetaObject::invokeMethod(server.get(), &kw::serial::VirtualRigServer::start,
                                  Qt::BlockingQueuedConnection);
    }
    ~RigHarness() {
        recording.release();
        QMetaObject::invokeMethod(
            server.get(), [this] { server.reset(); }, Qt::BlockingQueuedConnection);
        serverThread.quit();
        serverThread.wait();
    }

    /// A plan recording into <tmp>/session from the served rig.
    kw::serial::RecordingPlan plan(double duration, double transition, std::uint64_t seed) const {
        kw::serial::RecordingPlan p;
        p.session = (dir.path() + QStringLiteral("/session")).toStdString();
        p.run = "rec";
        p.duration = duration;
        p.transition = transition;
        p.seed = seed;
        return p;
    }

    /// Records with `plan` from the served rig, over a serial port transport on the pty, and
    /// waits (up to `timeoutMs`) for the recorder to finish.
    bool record(const kw::serial::RecordingPlan& plan, int timeoutMs = 20000) {
        recorder = recording.launch(
            plan, std::make_unique<kw::serial::SerialPortTransport>(server->devicePath()));
        QSignalSpy spy(recorder, &kw::serial::Recorder::finished);
        QMetaObject::invokeMethod(recorder, &kw::serial::Recorder::start, Qt::QueuedConnection);
        return spy.wait(timeoutMs) || spy.count() > 0;
    }

    std::vector<LogEntry> log() const { return readRigLog(logPath); }

    QTemporaryDir dir;
    QString logPath;
    QThread serverThread;
    std::unique_ptr<kw::serial::VirtualRigServer> server;
    kw::serial::RecorderThread recording;
    kw::serial::Recorder* recorder = nullptr; ///< recording's, lives on its thread
};

} // namespace kwtest
