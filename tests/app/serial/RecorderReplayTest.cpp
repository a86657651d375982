// The recorder driven through the transport seam by replayed rig byte streams, no rig and no
// pty: a good run, a CRC-bad line, a dropped sample, a disconnect, a watchdog stop and a rig
// that falls silent. After each the session opens, its rows are the S lines the stream
// carried, the counts and gaps are right, and the U commands the recorder wrote are METHOD.md
// §9's excitation. Every stream is also played cut into odd chunks and byte by byte: what is
// recorded never depends on how the bytes arrive.
#include "ReplayStreams.h"
#include "TestSupport.h"

#include "koopman/data/SessionIo.h"
#include "koopman/rigs/Excitation.h"
#include "serial/Recorder.h"
#include "serial/ReplayTransport.h"

#include <QDir>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>
#include <nlohmann/json.hpp>

#include <sys/mount.h>
#include <unistd.h>

using koopman::protocol::Message;
using koopman::protocol::MessageKind;
using kwtest::RigStream;

namespace {

constexpr double kTransition = 2.0;
constexpr std::uint64_t kSeed = 7;

/// One replayed recording: the stream saved to a file, played into a Recorder on this thread.
struct Replay {
    QTemporaryDir dir;
    kw::serial::RecordingOutcome outcome;
    QByteArray written;
    std::string folder;
    std::string sessionFolder; ///< where to record; empty: <dir>/session
    std::string runName = "replayed";

    bool run(const RigStream& stream, double duration, kw::serial::ReplayOptions options = {},
             double silenceLimit = 5.0) {
        const QString file = dir.filePath(QStringLiteral("rig.bytes"));
        if (!stream.save(file))
            return false;
        folder = sessionFolder.empty() ? dir.filePath(QStringLiteral("session")).toStdString()
                                       : sessionFolder;
        kw::serial::RecordingPlan plan;
        plan.session = folder;
        plan.run = runName;
        plan.duration = duration;
        plan.transition = kTransition;
        plan.seed = kSeed;
        plan.silenceLimit = silenceLimit;
        auto transport = std::make_unique<kw::serial::ReplayTransport>(file, options);
        kw::serial::ReplayTransport* replay = transport.get();
        kw::serial::Recorder recorder(plan, std::move(transport));
        QSignalSpy finished(&recorder, &kw::serial::Recorder::finished);
        recorder.start();
        if (finished.count() == 0 && !finished.wait(15000))
            return false;
        outcome = recorder.outcome();
        written = replay->written();
        return true;
    }

    [[nodiscard]] nlohmann::json recording() const {
        std::ifstream in(folder + "/session.json");
        return nlohmann::json::parse(in)["runs"][0]["recording"];
    }
};

std::vector<Message> ofKind(const std::vector<Message>& lines, MessageKind kind) {
    std::vector<Message> out;
    for (const Message& m : lines)
        if (m.kind == kind)
            out.push_back(m);
    return out;
}

/// The session opens and its one run holds exactly `rows` (the stream's whole S lines below
/// the plan), in order; its gaps are `gaps`.
void checkSession(const Replay& r, const std::vector<Message>& rows,
                  const std::vector<std::size_t>& gaps) {
    const koopman::Session session = koopman::loadSession(r.folder);
    QCOMPARE(session.runs.size(), std::size_t(1));
    const koopman::Run& run = session.runs.front();
    QCOMPARE(run.samples(), static_cast<koopman::Index>(rows.size()));
    for (koopman::Index i = 0; i < run.samples(); ++i) {
        const Message& s = rows[static_cast<std::size_t>(i)];
        QCOMPARE(run.t(i), s.tMs / 1000.0);
        QCOMPARE(run.u(i, 0), s.values[0]);   // the duty the rig reported
        QCOMPARE(run.aux(i, 0), s.values[1]); // its pressure
        QCOMPARE(run.y(i, 0), s.values[2]);   // its output
    }
    QCOMPARE(run.gaps, gaps);
    QCOMPARE(session.aux.front().name, std::string("chamber"));
}

/// The host's lines: SAFE and HELLO first; U 0 before START; then U k+1 after each recorded
/// S k inside the plan, valued at t = (k+1)·ts; SAFE last while the link was still up.
void checkCommands(const Replay& r, const std::vector<Message>& rows, std::size_t planned,
                   bool linkUpAtTheEnd = true) {
    const std::vector<Message> host = kwtest::hostLines(r.written);
    QVERIFY(host.size() >= 4);
    QVERIFY(host[0].kind == MessageKind::Safe);
    QVERIFY(host[1].kind == MessageKind::Hello);
    QVERIFY((host.back().kind == MessageKind::Safe) == linkUpAtTheEnd);
    std::size_t start = 0;
    while (start < host.size() && host[start].kind != MessageKind::Start)
        ++start;
    QVERIFY2(start < host.size(), "no START");
    QVERIFY(host[start - 1].kind == MessageKind::Update);
    QCOMPARE(host[start - 1].k, std::uint32_t(0));

    std::vector<std::uint32_t> expected{0};
    for (const Message& s : rows)
        if (s.k + 1 < planned)
            expected.push_back(s.k + 1);
    const std::vector<Message> updates = ofKind(host, MessageKind::Update);
    QCOMPARE(updates.size(), expected.size());
    const koopman::Excitation excitation(1, RigStream::dutyMin(), RigStream::dutyMax(), kTransition,
                                         kSeed);
    for (std::size_t i = 0; i < updates.size(); ++i) {
        QCOMPARE(updates[i].k, expected[i]);
        QCOMPARE(updates[i].values.size(), std::size_t(1));
        QCOMPARE(updates[i].values[0], excitation.value(0, double(expected[i]) * 0.1));
    }
}

/// A bad stream ended the run: incomplete, its reason says `words`, the samples before the
/// fault are the run (on disk, in session.json's counts), the session opens, and the rig was
/// told SAFE at the end.
void checkEndedBadly(const Replay& r, const RigStream& stream, std::size_t kept,
                     const std::string& words) {
    QVERIFY(!r.outcome.complete);
    QVERIFY(r.outcome.runCreated);
    QVERIFY2(r.outcome.reason.find(words) != std::string::npos, r.outcome.reason.c_str());
    QCOMPARE(r.outcome.counts.received, kept);
    QCOMPARE(r.outcome.onDisk, kept);
    const std::vector<Message> rows(stream.sent().begin(),
                                    stream.sent().begin() + static_cast<std::ptrdiff_t>(kept));
    checkSession(r, rows, {});
    const nlohmann::json rec = r.recording();
    QCOMPARE(rec["complete"].get<bool>(), false);
    QCOMPARE(rec["received"].get<std::size_t>(), kept);
    QCOMPARE(rec["on_disk"].get<std::size_t>(), kept);
    QCOMPARE(rec["reason"].get<std::string>(), r.outcome.reason);
    QVERIFY(kwtest::hostLines(r.written).back().kind == MessageKind::Safe);
}

/// The ways a stream is cut: all at once, 7 bytes every 2 ms, byte by byte.
std::vector<kw::serial::ReplayOptions> cuts() {
    kw::serial::ReplayOptions whole, odd, bytes;
    odd.chunkBytes = 7;
    odd.intervalMs = 2;
    bytes.chunkBytes = 1;
    return {whole, odd, bytes};
}

} // namespace

class RecorderReplayTest : public QObject {
    Q_OBJECT
private slots:
    void goodRun() {
        RigStream stream;
        stream.noise("\xff\xfe garbage after a reset\n").handshake().samples(0, 30).stopped();
        for (const kw::serial::ReplayOptions& cut : cuts()) {
            Replay r;
            QVERIFY(r.run(stream, 3.0, cut)); // 30 samples
            QVERIFY2(r.outcome.complete, r.outcome.reason.c_str());
            QCOMPARE(r.outcome.reason, std::string("planned samples recorded"));
            QCOMPARE(r.outcome.plannedSamples, std::size_t(30));
            QCOMPARE(r.outcome.counts.received, std::size_t(30));
            QCOMPARE(r.outcome.counts.dropped, std::size_t(0));
            QCOMPARE(r.outcome.counts.duplicates, std::size_t(0));
            QCOMPARE(r.outcome.counts.malformed,
                     std::size_t(0)); // noise before START is not counted
            QCOMPARE(r.outcome.rigLine, koopman::protocol::rigPayload(stream.identity()));
            checkSession(r, stream.sent(), {});
            checkCommands(r, stream.sent(), 30);
            QCOMPARE(ofKind(kwtest::hostLines(r.written), MessageKind::Stop).size(),
                     std::size_t(1));
            const nlohmann::json rec = r.recording();
            QCOMPARE(rec["complete"].get<bool>(), true);
            QCOMPARE(rec["received"].get<int>(), 30);
            QCOMPARE(rec["malformed"].get<int>(), 0);
        }
    }

    void crcBadLineIsCountedAndBecomesAGap() {
        RigStream stream;
        stream.handshake().samples(0, 10).corruptSample(10).samples(11, 20).stopped();
        for (const kw::serial::ReplayOptions& cut : cuts()) {
            Replay r;
            QVERIFY(r.run(stream, 2.0, cut));
            QVERIFY2(r.outcome.complete, r.outcome.reason.c_str());
            QCOMPARE(r.outcome.counts.received, std::size_t(19));
            QCOMPARE(r.outcome.counts.malformed, std::size_t(1));
            QCOMPARE(r.outcome.counts.dropped, std::size_t(1));
            QCOMPARE(r.outcome.gaps, std::vector<std::size_t>{9});
            checkSession(r, stream.sent(), {9});
            checkCommands(r, stream.sent(), 20); // no U 11: S 10 never arrived whole
            const nlohmann::json rec = r.recording();
            QCOMPARE(rec["malformed"].get<int>(), 1);
            QCOMPARE(rec["dropped"].get<int>(), 1);
        }
    }

    void droppedSampleIsAGapNeverInvented() {
        RigStream stream;
        stream.handshake().samples(0, 17).samples(18, 20).sample(18).stopped(); // 17 lost, 18 twice
        for (const kw::serial::ReplayOptions& cut : cuts()) {
            Replay r;
            QVERIFY(r.run(stream, 2.0, cut));
            QVERIFY2(r.outcome.complete, r.outcome.reason.c_str());
            QCOMPARE(r.outcome.counts.received, std::size_t(19));
            QCOMPARE(r.outcome.counts.dropped, std::size_t(1));
            QCOMPARE(r.outcome.counts.duplicates, std::size_t(0)); // the run ended at S 19
            QCOMPARE(r.outcome.counts.malformed, std::size_t(0));
            QCOMPARE(r.outcome.gaps, std::vector<std::size_t>{16});
            std::vector<Message> rows(stream.sent().begin(), stream.sent().end() - 1);
            checkSession(r, rows, {16});
            checkCommands(r, rows, 20);
            QCOMPARE(r.recording()["dropped"].get<int>(), 1);
        }
    }

    void duplicateIsCountedNotRecorded() {
        RigStream stream;
        stream.handshake().samples(0, 6).sample(4).samples(6, 10).stopped();
        Replay r;
        QVERIFY(r.run(stream, 1.0));
        QVERIFY2(r.outcome.complete, r.outcome.reason.c_str());
        QCOMPARE(r.outcome.counts.received, std::size_t(10));
        QCOMPARE(r.outcome.counts.duplicates, std::size_t(1));
        std::vector<Message> rows = stream.sent();
        rows.erase(rows.begin() + 6);
        checkSession(r, rows, {});
        checkCommands(r, rows, 10);
    }

    void disconnectInTheMiddleKeepsEverySample() {
        RigStream stream;
        stream.handshake().samples(0, 15).noise("S 15 1500 51.2 7"); // cut inside a line
        for (const kw::serial::ReplayOptions& cut : cuts()) {
            Replay r;
            QVERIFY(r.run(stream, 5.0, cut)); // 50 planned
            QVERIFY(!r.outcome.complete);
            QVERIFY(r.outcome.runCreated);
            QVERIFY2(r.outcome.reason.rfind("disconnected: replay of ", 0) == 0,
                     r.outcome.reason.c_str());
            QCOMPARE(r.outcome.counts.received, std::size_t(15));
            QCOMPARE(r.outcome.counts.malformed, std::size_t(0));
            checkSession(r, stream.sent(), {});
            checkCommands(r, stream.sent(), 50, false); // SAFE cannot reach a pulled cable
            const nlohmann::json rec = r.recording();
            QCOMPARE(rec["complete"].get<bool>(), false);
            QCOMPARE(rec["received"].get<int>(), 15);
        }
    }

    void watchdogStopEndsTheRunIncomplete() {
        RigStream stream;
        stream.handshake().samples(0, 8).rigError(5, "watchdog").stopped();
        Replay r;
        QVERIFY(r.run(stream, 2.0));
        QVERIFY(!r.outcome.complete);
        QCOMPARE(r.outcome.reason, std::string("the rig's watchdog stopped it (E 5 watchdog)"));
        QCOMPARE(r.outcome.counts.received, std::size_t(8));
        checkSession(r, stream.sent(), {});
        QCOMPARE(r.recording()["complete"].get<bool>(), false);
    }

    void silentRigIsGivenUp() {
        RigStream stream;
        stream.handshake().samples(0, 5);
        kw::serial::ReplayOptions open;
        open.disconnectAtEnd = false; // the link stays, the rig says nothing more
        Replay r;
        QVERIFY(r.run(stream, 2.0, open, 0.5));
        QVERIFY(!r.outcome.complete);
        QVERIFY2(r.outcome.reason.rfind("no sample from the rig for ", 0) == 0,
                 r.outcome.reason.c_str());
        QCOMPARE(r.outcome.stalls, std::size_t(1));
        QCOMPARE(r.outcome.counts.received, std::size_t(5));
        checkSession(r, stream.sent(), {});
    }

    // keepLink (the Serial panel): the run ends, the link stays; SAFE and PING are sent and the
    // rig's PONG makes the recorder Ready again, without a new HELLO.
    void keepLinkEndsTheRunNotTheLink() {
        RigStream stream;
        stream.handshake().samples(0, 10).stopped().stopped().line("PONG");
        QTemporaryDir dir;
        const QString file = QDir(dir.path()).filePath(QStringLiteral("keep.bytes"));
        QVERIFY(stream.save(file));
        kw::serial::ReplayOptions open;
        open.disconnectAtEnd = false;
        kw::serial::RecordingPlan plan;
        plan.session = QDir(dir.path()).filePath(QStringLiteral("keep-session")).toStdString();
        plan.run = "rec-01";
        plan.duration = 1.0; // 10 samples
        plan.keepLink = true;
        auto transport = std::make_unique<kw::serial::ReplayTransport>(file, open);
        kw::serial::ReplayTransport* replay = transport.get();
        kw::serial::Recorder recorder(plan, std::move(transport));
        QSignalSpy runs(&recorder, &kw::serial::Recorder::runFinished);
        QSignalSpy ready(&recorder, &kw::serial::Recorder::ready);
        QSignalSpy finished(&recorder, &kw::serial::Recorder::finished);
        recorder.start();
        QTRY_COMPARE_WITH_TIMEOUT(ready.count(), 2, 5000); // after the handshake, after the run
        QCOMPARE(runs.count(), 1);
        const auto outcome = runs.at(0).at(0).value<kw::serial::RecordingOutcome>();
        QVERIFY2(outcome.complete, outcome.reason.c_str());
        QCOMPARE(outcome.run, std::string("rec-01"));
        QCOMPARE(outcome.counts.received, std::size_t(10));
        QVERIFY(recorder.isReady());
        QVERIFY(replay->isOpen());
        QCOMPARE(finished.count(), 0);
        const QByteArray written = replay->written();
        QCOMPARE(written.count("HELLO"), 1);
        QVERIFY(written.lastIndexOf("PING") > written.lastIndexOf("STOP"));
    }

    // An emergency stop the rig does not answer is reported as such after 1 s.
    void emergencyStopWithoutAnswerIsReported() {
        RigStream stream;
        stream.handshake();
        QTemporaryDir dir;
        const QString file = QDir(dir.path()).filePath(QStringLiteral("mute.bytes"));
        QVERIFY(stream.save(file));
        kw::serial::ReplayOptions open;
        open.disconnectAtEnd = false; // the rig goes silent after its handshake
        kw::serial::RecordingPlan plan;
        plan.session = QDir(dir.path()).filePath(QStringLiteral("mute-session")).toStdString();
        plan.run = "rec-01";
        plan.duration = 1.0;
        plan.keepLink = true;
        auto transport = std::make_unique<kw::serial::ReplayTransport>(file, open);
        kw::serial::ReplayTransport* replay = transport.get();
        kw::serial::Recorder recorder(plan, std::move(transport));
        QSignalSpy ready(&recorder, &kw::serial::Recorder::ready);
        QSignalSpy safe(&recorder, &kw::serial::Recorder::safeReported);
        recorder.connectRig();
        QTRY_COMPARE_WITH_TIMEOUT(ready.count(), 1, 5000);
        recorder.emergencyStop();
        QVERIFY(replay->written().contains("SAFE"));
        QTRY_COMPARE_WITH_TIMEOUT(safe.count(), 1, 3000);
        QCOMPARE(safe.at(0).at(0).toBool(), false);
    }

    void hostBytesAreAlsoWrittenToAFile() {
        RigStream stream;
        stream.handshake().samples(0, 5).stopped();
        Replay r;
        kw::serial::ReplayOptions options;
        options.writtenPath = r.dir.filePath(QStringLiteral("host.bytes"));
        QVERIFY(r.run(stream, 0.5, options));
        QVERIFY2(r.outcome.complete, r.outcome.reason.c_str());
        QFile f(options.writtenPath);
        QVERIFY(f.open(QIODevice::ReadOnly));
        QCOMPARE(f.readAll(), r.written);
    }

    // Issue 12: a rig clock that repeats or goes backwards was recorded "complete", and the
    // loader then refused the whole session.
    void clockThatGoesBackwardsEndsTheRun() {
        RigStream stream;
        stream.handshake().samples(0, 10).sampleAt(10, 500).samples(11, 20).stopped();
        for (const kw::serial::ReplayOptions& cut : cuts()) {
            Replay r;
            QVERIFY(r.run(stream, 2.0, cut));
            checkEndedBadly(r, stream, 10, "sample k=10 t_ms=500: the rig's clock goes backwards");
        }
    }

    void clockThatRepeatsEndsTheRun() {
        RigStream stream;
        stream.handshake().samples(0, 10).sampleAt(10, 900).samples(11, 20).stopped();
        Replay r;
        QVERIFY(r.run(stream, 2.0));
        checkEndedBadly(r, stream, 10, "the rig's clock repeats (sample k=9 had t_ms=900)");
    }

    // Issue 12: a CRC-valid jump to k = 4294967295 ended the run at once as "complete: 50 of
    // 200", exit 0.
    void implausibleIndexJumpEndsTheRun() {
        RigStream stream;
        stream.handshake().samples(0, 50).sampleAt(4294967295u, 5000).samples(51, 60).stopped();
        Replay r;
        QVERIFY(r.run(stream, 20.0)); // 200 planned
        checkEndedBadly(r, stream, 50, "the rig's sample index is not plausible");
        QVERIFY2(r.outcome.reason.find("jumps 4294967246 samples ahead of k=49") !=
                     std::string::npos,
                 r.outcome.reason.c_str());
        // A gap whose clock moved as far is dropped samples, as before.
        RigStream gap;
        gap.handshake().samples(0, 10).samples(15, 20).stopped();
        Replay g;
        QVERIFY(g.run(gap, 2.0));
        QVERIFY2(g.outcome.complete, g.outcome.reason.c_str());
        QCOMPARE(g.outcome.counts.dropped, std::size_t(5));
    }

    void firstIndexBeyondThePlanEndsTheRun() {
        RigStream stream;
        stream.handshake().sampleAt(4294967295u, 0).samples(1, 5).stopped();
        Replay r;
        QVERIFY(r.run(stream, 2.0));
        checkEndedBadly(r, stream, 0, "beyond the 20 planned samples");
    }

    // Issue 12: a malformed handshake was reported as "no rig answered HELLO" (ts=0, MIN > MAX)
    // or accepted (proto=2, channels named t, a,b or twice), and the session then refused.
    void badHandshakeIsRefusedWithItsReason_data() {
        QTest::addColumn<QString>("rig");
        QTest::addColumn<QStringList>("channels");
        QTest::addColumn<QString>("words");
        const QString rig =
            QStringLiteral("RIG proto=1 name=bad ts=0.1 inputs=1 pressures=1 outputs=1");
        const QString in = QStringLiteral("CH in 1 duty counts 51.2 153.6");
        const QString p = QStringLiteral("CH p 1 chamber kPa 0 100");
        const QString out = QStringLiteral("CH out 1 angle deg -10 120");
        QTest::newRow("proto=2")
            << QStringLiteral("RIG proto=2 name=bad ts=0.1 inputs=1 pressures=1 outputs=1")
            << QStringList{in, p, out}
            << QStringLiteral("the rig speaks protocol version 2, this host speaks version 1");
        QTest::newRow("ts=0") << QStringLiteral(
                                     "RIG proto=1 name=bad ts=0 inputs=1 pressures=1 outputs=1")
                              << QStringList{in, p, out}
                              << QStringLiteral("not a plausible sample period");
        QTest::newRow("ts absurd")
            << QStringLiteral("RIG proto=1 name=bad ts=1000000 inputs=1 pressures=1 outputs=1")
            << QStringList{in, p, out}
            << QStringLiteral("ts=1000000 s is not a plausible sample period");
        QTest::newRow("no outputs")
            << QStringLiteral("RIG proto=1 name=bad ts=0.1 inputs=1 pressures=1 outputs=0")
            << QStringList{in, p} << QStringLiteral("outputs >= 1");
        QTest::newRow("MIN > MAX")
            << rig << QStringList{QStringLiteral("CH in 1 duty counts 153.6 51.2"), p, out}
            << QStringLiteral("channel in 1 'duty': MIN 153.6 is above MAX 51.2");
        QTest::newRow("named t") << rig
                                 << QStringList{in, p, QStringLiteral("CH out 1 t deg -10 120")}
                                 << QStringLiteral("it is named 't', the name of the time column");
        QTest::newRow("a,b") << rig
                             << QStringList{in, p, QStringLiteral("CH out 1 a,b deg -10 120")}
                             << QStringLiteral("its name 'a,b' may hold only printable ASCII");
        QTest::newRow("quote") << rig
                               << QStringList{in, p, QStringLiteral("CH out 1 a\"b deg -10 120")}
                               << QStringLiteral(
                                      "may hold only printable ASCII characters other than");
        QTest::newRow("twice") << rig
                               << QStringList{in, QStringLiteral("CH p 1 duty kPa 0 100"), out}
                               << QStringLiteral("channel p 1 is named 'duty' like channel in 1");
        QTest::newRow("control character")
            << rig << QStringList{in, p, QStringLiteral("CH out 1 an\x01gle deg -10 120")}
            << QStringLiteral("its name 'an\\x01gle'");
        QTest::newRow("unit control")
            << rig << QStringList{in, p, QStringLiteral("CH out 1 angle d\x1b[2Jg -10 120")}
            << QStringLiteral("its unit 'd\\x1B[2Jg'");
    }
    void badHandshakeIsRefusedWithItsReason() {
        QFETCH(QString, rig);
        QFETCH(QStringList, channels);
        QFETCH(QString, words);
        RigStream stream;
        stream.line(rig.toStdString());
        for (const QString& ch : channels)
            stream.line(ch.toStdString());
        stream.line("READY").samples(0, 10).stopped();
        Replay r;
        QVERIFY(r.run(stream, 1.0));
        QVERIFY(!r.outcome.runCreated);
        QVERIFY(!r.outcome.complete);
        const std::string& why = r.outcome.reason;
        QVERIFY2(why.rfind("rig handshake: ", 0) == 0, why.c_str());
        QVERIFY2(why.find(words.toStdString()) != std::string::npos, why.c_str());
        for (const char c : why) // one line, nothing a name could fake output with
            QVERIFY2(static_cast<unsigned char>(c) >= 0x20, why.c_str());
        QVERIFY(!QFile::exists(QString::fromStdString(r.folder)));
        QVERIFY(kwtest::hostLines(r.written).back().kind == MessageKind::Safe);
    }

    // Issue 12: a 10,000-character run name gave a raw filesystem error after the handshake
    // and left an empty folder. Now refused before the link is even opened.
    void badRunNameIsRefusedBeforeConnecting() {
        RigStream stream;
        stream.handshake().samples(0, 10).stopped();
        for (const std::string& name :
             {std::string(10000, 'r'), std::string("a\nb"), std::string("../x")}) {
            Replay r;
            r.runName = name;
            QVERIFY(r.run(stream, 1.0));
            QVERIFY(!r.outcome.runCreated);
            QVERIFY2(r.outcome.reason.rfind("run name ", 0) == 0, r.outcome.reason.c_str());
            QVERIFY(r.outcome.reason.size() < 200);
            QVERIFY(r.outcome.reason.find('\n') == std::string::npos);
            QVERIFY(r.written.isEmpty()); // the rig was never woken
            QVERIFY(!QFile::exists(QString::fromStdString(r.folder)));
        }
    }

    // Issue 12: when the disk filled during a recording the CSV write errors were ignored (2,500
    // received, 1,624 in the CSV, once a row cut inside a number). A tmpfs of 128 KiB fills.
    void fullDiskEndsTheRunWithWhatIsOnDisk() {
        if (::geteuid() != 0)
            QSKIP("needs root to mount a small tmpfs");
        QTemporaryDir dir;
        const QString mnt = dir.filePath(QStringLiteral("mnt"));
        QVERIFY(QDir().mkpath(mnt));
        if (::mount("tmpfs", mnt.toLocal8Bit().constData(), "tmpfs", 0, "size=128k") != 0)
            QSKIP("mounting a tmpfs is not allowed here");
        struct Unmount {
            QString path;
            ~Unmount() { ::umount2(path.toLocal8Bit().constData(), MNT_DETACH); }
        } unmount{mnt};
        RigStream stream;
        stream.handshake().samples(0, 20000).stopped();
        Replay r;
        r.sessionFolder = (mnt + QStringLiteral("/session")).toStdString();
        QVERIFY(r.run(stream, 2000.0)); // 20,000 planned: far more than fits
        QVERIFY(!r.outcome.complete);
        QVERIFY(r.outcome.runCreated);
        const std::size_t onDisk = r.outcome.onDisk;
        QVERIFY(onDisk > 100 && onDisk < 20000);
        const std::string& why = r.outcome.reason;
        QVERIFY2(why.find(r.folder + "/runs/replayed.csv: writing row " +
                          std::to_string(onDisk + 1) + " failed (No space left on device); " +
                          std::to_string(onDisk) + " rows are safely on disk") != std::string::npos,
                 why.c_str());
        QCOMPARE(r.outcome.counts.received, onDisk + 1); // the one that did not fit was received
        // Every sample the rig sent up to the fault is the run, whole; the entry says so.
        const std::vector<Message> rows(
            stream.sent().begin(), stream.sent().begin() + static_cast<std::ptrdiff_t>(onDisk));
        checkSession(r, rows, {});
        const nlohmann::json rec = r.recording();
        QCOMPARE(rec["complete"].get<bool>(), false);
        QCOMPARE(rec["on_disk"].get<std::size_t>(), onDisk);
        QCOMPARE(rec["received"].get<std::size_t>(), onDisk + 1);
        QCOMPARE(rec["reason"].get<std::string>(), why);
        QVERIFY(kwtest::hostLines(r.written).back().kind == MessageKind::Safe);
        QVERIFY(!QFile::exists(QString::fromStdString(r.folder + "/runs/.replayed.reserve")));
    }

    void missingReplayFileIsOneLineAndNoRun() {
        kw::serial::RecordingPlan plan;
        QTemporaryDir dir;
        plan.session = dir.filePath(QStringLiteral("session")).toStdString();
        plan.run = "x";
        plan.duration = 1;
        kw::serial::Recorder recorder(plan, std::make_unique<kw::serial::ReplayTransport>(
                                                dir.filePath(QStringLiteral("none.bytes"))));
        QSignalSpy finished(&recorder, &kw::serial::Recorder::finished);
        recorder.start();
        QVERIFY(finished.count() == 1 || finished.wait(2000));
        QVERIFY(!recorder.outcome().runCreated);
        QVERIFY2(recorder.outcome().reason.find("none.bytes") != std::string::npos,
                 recorder.outcome().reason.c_str());
        QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("session"))));
    }
};

QTEST_GUILESS_MAIN(RecorderReplayTest)
#include "RecorderReplayTest.moc"
