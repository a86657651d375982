// koopman-cli rig and koopman-cli record as processes: the device path on the first line, a
// complete recording, an interrupted one (SIGINT) that leaves the rig safe and the run kept.
#include "TestSupport.h"

#include "koopman/data/SessionIo.h"

#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include "RigProcess.h"

#include <QtTest>

#include <QDir>
#include <QSerialPort>

#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>

#include <sys/mount.h>
#include <unistd.h>

namespace {
const QString kCli = QStringLiteral(KW_BIN_DIR "/koopman-cli");

int countLines(const QString& path, const QByteArray& needle) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return 0;
    int n = 0;
    for (const QByteArray& line : f.readAll().split('\n'))
        n += line.startsWith(needle) ? 1 : 0;
    return n;
}
/// The rig at 20 times real time (recording tests need no clock).
struct RigProcess : kwtest::RigProcess {
    bool start(const QString& logPath, const QStringList& extra = {}) {
        return kwtest::RigProcess::start(kCli, logPath,
                                         QStringList{QStringLiteral("--speed"), QStringLiteral("20")} +
                                             extra);
    }
};

QStringList recordArgs(const QString& port, const QString& session, const QString& run,
                       const QString& duration) {
    return {QStringLiteral("record"), QStringLiteral("--port"), port, QStringLiteral("--session"),
            session, QStringLiteral("--run"), run, QStringLiteral("--duration"), duration,
            QStringLiteral("--transition"), QStringLiteral("2")};
}

nlohmann::json sessionJson(const QString& session) {
    std::ifstream in((session + QStringLiteral("/session.json")).toStdString());
    return nlohmann::json::parse(in);
}

/// The highest k of a `U k` the rig received: the recorder sends U k only once row k-1 is
/// written, so at least that many rows are on disk.
int highestUpdate(const QString& log) {
    QFile f(log);
    int highest = 0;
    if (!f.open(QIODevice::ReadOnly))
        return highest;
    for (const QByteArray& line : f.readAll().split('\n'))
        if (line.startsWith("rx U "))
            highest = std::max(highest, line.split(' ').value(2).toInt());
    return highest;
}

} // namespace

class RigRecordCliTest : public QObject {
    Q_OBJECT
private slots:
    void recordThenInterrupt() {
        QTemporaryDir dir;
        const QString log = dir.filePath(QStringLiteral("rig.log"));
        QProcess rig;
        rig.start(kCli, {QStringLiteral("rig"), QStringLiteral("--virtual"), QStringLiteral("soft2d"),
                         QStringLiteral("--pty"), QStringLiteral("--speed"), QStringLiteral("20"),
                         QStringLiteral("--log"), log});
        QVERIFY(rig.waitForStarted(5000));
        QTRY_VERIFY_WITH_TIMEOUT(rig.canReadLine(), 5000);
        const QString port = QString::fromLocal8Bit(rig.readLine()).trimmed();
        QVERIFY2(port.startsWith(QStringLiteral("/dev/")), qPrintable(port));

        const QString session = dir.filePath(QStringLiteral("sess"));
        const auto recordArgs = [&](const QString& run, const QString& duration) {
            return QStringList{QStringLiteral("record"), QStringLiteral("--port"), port,
                               QStringLiteral("--session"), session, QStringLiteral("--run"), run,
                               QStringLiteral("--duration"), duration,
                               QStringLiteral("--transition"), QStringLiteral("2")};
        };
        QProcess record;
        record.start(kCli, recordArgs(QStringLiteral("a"), QStringLiteral("3")));
        QVERIFY(record.waitForFinished(20000));
        QCOMPARE(record.exitCode(), 0);
        QVERIFY(record.readAllStandardOutput().startsWith("complete: 30 of 30 samples"));

        // A long run, interrupted after a moment: exit 1, run kept incomplete, rig told SAFE.
        const int safeBefore = countLines(log, "rx SAFE");
        QProcess longRecord;
        longRecord.start(kCli, recordArgs(QStringLiteral("b"), QStringLiteral("1000")));
        QVERIFY(longRecord.waitForStarted(5000));
        QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(session + QStringLiteral("/runs/b.csv")), 5000);
        QTest::qWait(300);
        ::kill(static_cast<pid_t>(longRecord.processId()), SIGINT);
        QVERIFY(longRecord.waitForFinished(10000));
        QCOMPARE(longRecord.exitStatus(), QProcess::NormalExit);
        QCOMPARE(longRecord.exitCode(), 1);
        QVERIFY(longRecord.readAllStandardError().contains("interrupted (SIGINT)"));
        QTRY_VERIFY_WITH_TIMEOUT(countLines(log, "rx SAFE") > safeBefore, 3000);

        std::ifstream in((session + QStringLiteral("/session.json")).toStdString());
        const nlohmann::json j = nlohmann::json::parse(in);
        QCOMPARE(j["runs"].size(), size_t(2));
        QCOMPARE(j["runs"][0]["recording"]["complete"].get<bool>(), true);
        QCOMPARE(j["runs"][1]["recording"]["complete"].get<bool>(), false);
        const koopman::Session s = koopman::loadSession(session.toStdString());
        QCOMPARE(s.runs[1].samples(),
                 koopman::Index(j["runs"][1]["recording"]["received"].get<int>()));
        QVERIFY(s.runs[1].samples() > 0);

        // A taken run name is refused with one line and exit 2.
        QProcess again;
        again.start(kCli, recordArgs(QStringLiteral("a"), QStringLiteral("1")));
        QVERIFY(again.waitForFinished(20000));
        QCOMPARE(again.exitCode(), 2);
        QVERIFY(again.readAllStandardError().contains("exists already"));

        rig.terminate(); // SIGTERM: the rig closes its pty and exits 0
        QVERIFY(rig.waitForFinished(5000));
        QCOMPARE(rig.exitCode(), 0);
    }

    // Issue 12: SIGHUP (the terminal closed) during `record` exited without SAFE and without
    // finishing the run.
    void hangUpLeavesTheRigSafeAndTheRunFinished() {
        QTemporaryDir dir;
        RigProcess rig;
        QVERIFY(rig.start(dir.filePath(QStringLiteral("rig.log"))));
        const QString session = dir.filePath(QStringLiteral("sess"));
        QProcess record;
        record.start(kCli, recordArgs(rig.port, session, QStringLiteral("h"), QStringLiteral("1000")));
        QVERIFY(record.waitForStarted(5000));
        QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(session + QStringLiteral("/runs/h.csv")), 5000);
        QTest::qWait(300);
        ::kill(static_cast<pid_t>(record.processId()), SIGHUP);
        QVERIFY(record.waitForFinished(10000));
        QCOMPARE(record.exitStatus(), QProcess::NormalExit);
        QCOMPARE(record.exitCode(), 1);
        QVERIFY(record.readAllStandardError().contains("hung up (SIGHUP"));
        QTRY_VERIFY_WITH_TIMEOUT(countLines(rig.log, "rx SAFE") >= 2, 3000); // first and last
        const nlohmann::json rec = sessionJson(session)["runs"][0]["recording"];
        QCOMPARE(rec["complete"].get<bool>(), false);
        QVERIFY(rec["reason"].get<std::string>().find("SIGHUP") != std::string::npos);
        const koopman::Session s = koopman::loadSession(session.toStdString());
        QVERIFY(s.runs[0].samples() > 0);
        QCOMPARE(s.runs[0].samples(), koopman::Index(rec["received"].get<int>()));
        QCOMPARE(s.runs[0].samples(), koopman::Index(rec["on_disk"].get<int>()));
    }

    // Issue 12: a 10,000-character run name failed only after the handshake, with a raw
    // `filesystem error`, and left an empty folder; a runs/ symlink out of the session was
    // written through.
    void badRunNameAndEscapingRunsLinkAreRefused() {
        QTemporaryDir dir;
        RigProcess rig;
        QVERIFY(rig.start(dir.filePath(QStringLiteral("rig.log"))));
        const QString session = dir.filePath(QStringLiteral("sess"));
        QProcess longName;
        longName.start(kCli, recordArgs(rig.port, session, QString(10000, QLatin1Char('r')),
                                        QStringLiteral("1")));
        QVERIFY(longName.waitForFinished(10000));
        QCOMPARE(longName.exitCode(), 2);
        const QByteArray err = longName.readAllStandardError();
        QCOMPARE(err.count('\n'), 1);
        QVERIFY2(err.contains("longer than 100 characters"), err.constData());
        QVERIFY2(err.size() < 300, err.constData());
        QVERIFY(!QFile::exists(session));
        QCOMPARE(countLines(rig.log, "rx HELLO"), 0); // refused before the rig was woken

        QProcess first;
        first.start(kCli, recordArgs(rig.port, session, QStringLiteral("a"), QStringLiteral("1")));
        QVERIFY(first.waitForFinished(20000));
        QCOMPARE(first.exitCode(), 0);
        const QString outside = dir.filePath(QStringLiteral("outside"));
        QVERIFY(QDir(session).rename(QStringLiteral("runs"), outside));
        QVERIFY(QFile::link(outside, session + QStringLiteral("/runs")));
        QProcess linked;
        linked.start(kCli, recordArgs(rig.port, session, QStringLiteral("b"), QStringLiteral("1")));
        QVERIFY(linked.waitForFinished(20000));
        QCOMPARE(linked.exitCode(), 2);
        const QByteArray linkErr = linked.readAllStandardError();
        QVERIFY2(linkErr.contains("outside the session folder"), linkErr.constData());
        QVERIFY2(linkErr.contains((session + QStringLiteral("/runs")).toLocal8Bit()),
                 linkErr.constData());
        QVERIFY(!QFile::exists(outside + QStringLiteral("/b.csv")));
        QCOMPARE(sessionJson(session)["runs"].size(), std::size_t(1));
    }

    // Issue 12 (fault test): kill -9 mid-run. The session opens, every sample the recorder
    // had acknowledged (sent U k+1 for) is on disk, and a torn last line is never a sample.
    void killedRecorderKeepsEveryWrittenSample() {
        QTemporaryDir dir;
        RigProcess rig;
        QVERIFY(rig.start(dir.filePath(QStringLiteral("rig.log"))));
        const QString session = dir.filePath(QStringLiteral("sess"));
        QProcess record;
        record.start(kCli, recordArgs(rig.port, session, QStringLiteral("k"), QStringLiteral("1000")));
        QVERIFY(record.waitForStarted(5000));
        QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(session + QStringLiteral("/runs/k.csv")), 5000);
        QTest::qWait(700);
        ::kill(static_cast<pid_t>(record.processId()), SIGKILL);
        QVERIFY(record.waitForFinished(5000));
        QCOMPARE(record.exitStatus(), QProcess::CrashExit);
        QTest::qWait(200); // the rig's log catches up
        const int acknowledged = highestUpdate(rig.log);
        QVERIFY(acknowledged > 20);
        koopman::Session s = koopman::loadSession(session.toStdString());
        const koopman::Index rows = s.runs[0].samples();
        QVERIFY2(rows >= acknowledged, qPrintable(QStringLiteral("%1 rows, U %2 sent").arg(rows).arg(acknowledged)));
        QCOMPARE(sessionJson(session)["runs"][0]["recording"]["complete"].get<bool>(), false);
        // A line cut inside a number (power lost mid-write) is dropped, with a warning.
        {
            QFile csv(session + QStringLiteral("/runs/k.csv"));
            QVERIFY(csv.open(QIODevice::Append));
            csv.write("99.9,51.2,3");
        }
        s = koopman::loadSession(session.toStdString());
        QCOMPARE(s.runs[0].samples(), rows);
        QVERIFY(!s.warnings.empty());
    }

    // Issue 12 (fault test): two recorders writing runs into one session at the same time
    // left one run `complete: false, received: 0` every time.
    void twoRecordersOnOneSessionKeepBothRuns() {
        QTemporaryDir dir;
        RigProcess rig1, rig2;
        QVERIFY(rig1.start(dir.filePath(QStringLiteral("rig1.log")),
                           {QStringLiteral("--drop-every"), QStringLiteral("7")}));
        QVERIFY(rig2.start(dir.filePath(QStringLiteral("rig2.log")),
                           {QStringLiteral("--drop-every"), QStringLiteral("8")}));
        const QString session = dir.filePath(QStringLiteral("sess"));
        QProcess a, b;
        a.start(kCli, recordArgs(rig1.port, session, QStringLiteral("a"), QStringLiteral("20")));
        b.start(kCli, recordArgs(rig2.port, session, QStringLiteral("b"), QStringLiteral("15")));
        QVERIFY(a.waitForFinished(30000));
        QVERIFY(b.waitForFinished(30000));
        QVERIFY2(a.exitCode() == 0, a.readAllStandardError().constData());
        QVERIFY2(b.exitCode() == 0, b.readAllStandardError().constData());
        const nlohmann::json j = sessionJson(session);
        QCOMPARE(j["runs"].size(), std::size_t(2));
        // (Neither rig withholds its last line: every planned sample is received or dropped.)
        const koopman::Session s = koopman::loadSession(session.toStdString());
        for (const koopman::Run& run : s.runs) {
            const nlohmann::json& rec = run.extra["recording"];
            QVERIFY2(rec["complete"].get<bool>(), run.name.c_str());
            QCOMPARE(run.samples(), koopman::Index(rec["received"].get<int>()));
            QCOMPARE(rec["received"].get<int>() + rec["dropped"].get<int>(),
                     run.name == "a" ? 200 : 150);
            QVERIFY(!run.gaps.empty());
        }
    }

    // Issue 12: a port held by another process, as root, said "add your user to the 'dialout'
    // group". It is busy, and says so.
    void busyPortSaysBusy() {
        QTemporaryDir dir;
        RigProcess rig;
        QVERIFY(rig.start(dir.filePath(QStringLiteral("rig.log"))));
        QSerialPort holder(rig.port);
        QVERIFY2(holder.open(QIODevice::ReadWrite), qPrintable(holder.errorString()));
        QProcess record;
        record.start(kCli, recordArgs(rig.port, dir.filePath(QStringLiteral("s")), QStringLiteral("r"),
                                      QStringLiteral("1")));
        QVERIFY(record.waitForFinished(20000));
        QCOMPARE(record.exitCode(), 2);
        const QByteArray err = record.readAllStandardError();
        QCOMPARE(err.count('\n'), 1);
        QVERIFY2(err.contains("is busy: another process has it open or locked"), err.constData());
        QVERIFY2(err.contains(QByteArray::number(QCoreApplication::applicationPid())),
                 err.constData());
        QVERIFY2(!err.contains("dialout"), err.constData());
    }

    // Issue 12 (fault test): the disk fills during `record`. The CLI says how many rows are
    // on disk, and that is what the session holds.
    void fullDiskIsReportedWithTheRowsOnDisk() {
        if (::geteuid() != 0)
            QSKIP("needs root to mount a small tmpfs");
        QTemporaryDir dir;
        const QString mnt = dir.filePath(QStringLiteral("mnt"));
        QVERIFY(QDir().mkpath(mnt));
        if (::mount("tmpfs", mnt.toLocal8Bit().constData(), "tmpfs", 0, "size=64k") != 0)
            QSKIP("mounting a tmpfs is not allowed here");
        struct Unmount {
            QString path;
            ~Unmount() { ::umount2(path.toLocal8Bit().constData(), MNT_DETACH); }
        } unmount{mnt};
        RigProcess rig;
        QVERIFY(rig.start(dir.filePath(QStringLiteral("rig.log")),
                          {QStringLiteral("--speed"), QStringLiteral("200")}));
        const QString session = mnt + QStringLiteral("/sess");
        QProcess record;
        record.start(kCli, recordArgs(rig.port, session, QStringLiteral("full"),
                                      QStringLiteral("1000")) + QStringList{QStringLiteral("--json")});
        QVERIFY(record.waitForFinished(60000));
        QCOMPARE(record.exitCode(), 1);
        const QByteArray err = record.readAllStandardError();
        const nlohmann::json out = nlohmann::json::parse(record.readAllStandardOutput().toStdString());
        const int onDisk = out["on_disk"].get<int>();
        QVERIFY(onDisk > 100);
        QVERIFY2(err.contains((session + QStringLiteral("/runs/full.csv: writing row %1 failed (No "
                                                       "space left on device); %2 rows are safely on disk")
                                   .arg(onDisk + 1).arg(onDisk)).toLocal8Bit()),
                 err.constData());
        const koopman::Session s = koopman::loadSession(session.toStdString());
        QCOMPARE(s.runs[0].samples(), koopman::Index(onDisk));
        QCOMPARE(sessionJson(session)["runs"][0]["recording"]["on_disk"].get<int>(), onDisk);
        QVERIFY(s.warnings.empty()); // no torn line: whole rows only
        QTRY_VERIFY_WITH_TIMEOUT(countLines(rig.log, "rx SAFE") >= 2, 3000);
    }

    void badOptionsFailWithOneLine() {
        QProcess p;
        p.start(kCli, {QStringLiteral("rig"), QStringLiteral("--virtual"), QStringLiteral("soft9d"),
                       QStringLiteral("--pty")});
        QVERIFY(p.waitForFinished(10000));
        QCOMPARE(p.exitCode(), 2);
        const QByteArray err = p.readAllStandardError();
        QCOMPARE(err.count('\n'), 1);
        QVERIFY2(err.contains("soft9d"), err.constData());
        QProcess r;
        r.start(kCli, {QStringLiteral("record"), QStringLiteral("--port"), QStringLiteral("/dev/null-kw"),
                       QStringLiteral("--session"), QStringLiteral("/tmp/x"), QStringLiteral("--run"),
                       QStringLiteral("r"), QStringLiteral("--duration"), QStringLiteral("1"),
                       QStringLiteral("--transition"), QStringLiteral("2")});
        QVERIFY(r.waitForFinished(10000));
        QCOMPARE(r.exitCode(), 2);
        QVERIFY(r.readAllStandardError().contains("/dev/null-kw"));
    }
};

QTEST_GUILESS_MAIN(RigRecordCliTest)
#include "RigRecordCliTest.moc"
