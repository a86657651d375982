// The recorder against the virtual rig over a real pseudo-terminal: every sample the rig sent
// is recorded, in order, matching the rig's own log; the commands follow METHOD.md §9; a
// pulled cable leaves a loadable incomplete run; corrupt lines are counted, lost lines are gaps.
#include "RigHarness.h"
#include "TestSupport.h"

#include "koopman/data/SessionIo.h"
#include "koopman/protocol/FrameWriter.h"
#include "koopman/rigs/Excitation.h"

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

using koopman::protocol::MessageKind;
using kwtest::LogEntry;

namespace {

std::vector<koopman::protocol::Message> messagesTagged(const std::vector<LogEntry>& log,
                                                       const std::string& tag, MessageKind kind) {
    std::vector<koopman::protocol::Message> out;
    for (const LogEntry& e : log)
        if (e.tag == tag && e.message && e.message->kind == kind)
            out.push_back(*e.message);
    return out;
}

nlohmann::json sessionJson(const QString& folder) {
    std::ifstream in((folder + QStringLiteral("/session.json")).toStdString());
    return nlohmann::json::parse(in);
}

// The rig's rule, replayed from its log: the duty of S k is the latest U (by k, not in the
// future) the rig had received before it sent S k; MIN before any U.
void checkAppliedDutiesFollowCommands(const std::vector<LogEntry>& log, double restingDuty) {
    std::map<std::uint32_t, std::vector<double>> received;
    std::vector<double> applied{restingDuty};
    for (const LogEntry& e : log) {
        if (!e.message && e.tag != "tx-corrupt")
            continue;
        if (e.tag == "rx" && e.message->kind == MessageKind::Update) {
            received[e.message->k] = e.message->values;
        } else if (e.tag == "rx" && (e.message->kind == MessageKind::Start)) {
            for (auto it = received.begin(); it != received.end();)
                it = it->first == 0 ? std::next(it) : received.erase(it);
        } else if (e.tag.rfind("tx", 0) == 0) {
            koopman::protocol::Rejection why{};
            // Corrupted lines carry the payload intact: re-frame to read it.
            const std::string payload = e.line.substr(0, e.line.rfind('*'));
            const auto m = koopman::protocol::FrameParser::parseLine(
                koopman::protocol::frame(payload).substr(0, payload.size() + 3), &why);
            if (!m || m->kind != MessageKind::Sample)
                continue;
            auto it = received.upper_bound(m->k);
            if (it != received.begin()) {
                --it;
                applied = it->second;
                received.erase(received.begin(), std::next(it));
            }
            QCOMPARE(m->values.front(), applied.front());
        }
    }
}

} // namespace

class RecorderPtyTest : public QObject {
    Q_OBJECT
private slots:
    void recordsEverySampleTheRigSent() {
        kw::serial::VirtualRigOptions options;
        options.rig = "soft2d";
        options.speed = 20;
        options.seed = 3;
        kwtest::RigHarness h(options);
        const auto plan = h.plan(6.0, 2.0, 11); // 60 samples, 0.3 s at 20x
        QVERIFY(h.record(plan));
        const auto& out = h.recorder->outcome();
        QVERIFY2(out.complete, out.reason.c_str());
        QCOMPARE(out.counts.received, size_t(60));
        QCOMPARE(out.counts.dropped, size_t(0));
        QCOMPARE(out.counts.duplicates, size_t(0));
        QCOMPARE(out.counts.malformed, size_t(0));
        QVERIFY(out.gaps.empty());

        // The host leaves the rig safe when it is done.
        QTRY_VERIFY_WITH_TIMEOUT(!messagesTagged(h.log(), "rx", MessageKind::Safe).empty(), 3000);
        const auto log = h.log();
        const auto sent = messagesTagged(log, "tx", MessageKind::Sample);
        QVERIFY(sent.size() >= 60);

        const QString folder = h.dir.path() + QStringLiteral("/session");
        koopman::Session session = koopman::loadSession(folder.toStdString());
        QCOMPARE(session.runs.size(), size_t(1));
        const koopman::Run& run = session.runs.front();
        QCOMPARE(run.samples(), koopman::Index(60));
        QCOMPARE(session.inputs.front().name, std::string("duty"));
        QCOMPARE(session.aux.size(), size_t(1));
        for (koopman::Index k = 0; k < 60; ++k) {
            const auto& s = sent[static_cast<std::size_t>(k)];
            QCOMPARE(s.k, std::uint32_t(k));
            QCOMPARE(run.t(k), s.tMs / 1000.0);
            QCOMPARE(run.u(k, 0), s.values[0]);   // the duty the rig applied
            QCOMPARE(run.aux(k, 0), s.values[1]); // its chamber pressure
            QCOMPARE(run.y(k, 0), s.values[2]);   // its flex angle
        }

        // The commands: U 0 before START, then U k+1 after each S k, valued at t = k·ts.
        const auto updates = messagesTagged(log, "rx", MessageKind::Update);
        QCOMPARE(updates.size(), size_t(60));
        const koopman::Excitation excitation(1, 51.2, 153.6, 2.0, 11);
        for (std::size_t k = 0; k < updates.size(); ++k) {
            QCOMPARE(updates[k].k, std::uint32_t(k));
            QCOMPARE(updates[k].values.front(), excitation.value(0, double(k) * 0.1));
        }
        bool startAfterU0 = false;
        for (const LogEntry& e : log) {
            if (e.message && e.tag == "rx" && e.message->kind == MessageKind::Update)
                startAfterU0 = true;
            if (e.message && e.tag == "rx" && e.message->kind == MessageKind::Start) {
                QVERIFY2(startAfterU0, "START came before U 0");
                break;
            }
        }
        checkAppliedDutiesFollowCommands(log, 51.2);

        const nlohmann::json rec = sessionJson(folder)["runs"][0]["recording"];
        QCOMPARE(rec["complete"].get<bool>(), true);
        QCOMPARE(rec["received"].get<int>(), 60);
        QCOMPARE(
            rec["rig"].get<std::string>(),
            std::string("RIG proto=1 name=soft2d-virtual ts=0.1 inputs=1 pressures=1 outputs=1"));
    }

    void commandsFollowTheConformanceExcitation() {
        // METHOD.md §9's reference vector: 3 inputs, T = 3 s, seed 42, in soft3d's duty range.
        std::ifstream csv(kwtest::dataDir() / "conformance" / "excite-m3-T3-seed42.csv");
        QVERIFY(csv.good());
        std::string line;
        std::getline(csv, line);
        std::vector<std::vector<double>> expected;
        while (std::getline(csv, line)) {
            std::stringstream ss(line);
            std::string cell;
            std::vector<double> row;
            while (std::getline(ss, cell, ','))
                row.push_back(std::stod(cell));
            expected.push_back({row[1], row[2], row[3]});
        }
        QCOMPARE(expected.size(), size_t(50));

        kw::serial::VirtualRigOptions options;
        options.rig = "soft3d";
        options.speed = 20;
        kwtest::RigHarness h(options);
        QVERIFY(h.record(h.plan(5.0, 3.0, 42)));
        QVERIFY2(h.recorder->outcome().complete, h.recorder->outcome().reason.c_str());
        const auto updates = messagesTagged(h.log(), "rx", MessageKind::Update);
        QCOMPARE(updates.size(), size_t(50));
        for (std::size_t k = 0; k < 50; ++k)
            for (std::size_t i = 0; i < 3; ++i)
                KW_EXPECT_NEAR(updates[k].values[i], expected[k][i], 1e-12);
        const koopman::Session s =
            koopman::loadSession((h.dir.path() + QStringLiteral("/session")).toStdString());
        QCOMPARE(s.inputCount(), 3);
        QCOMPARE(s.outputCount(), 2);
        QCOMPARE(s.aux.size(), size_t(3));
    }

    void pulledCableKeepsIncompleteRun() {
        kw::serial::VirtualRigOptions options;
        options.speed = 20;
        options.disconnectAfter = 25;
        kwtest::RigHarness h(options);
        QVERIFY(h.record(h.plan(10.0, 2.0, 1)));
        const auto& out = h.recorder->outcome();
        QVERIFY(!out.complete);
        QVERIFY2(out.reason.find("disconnected") != std::string::npos, out.reason.c_str());
        QCOMPARE(out.counts.received, size_t(25));

        const QString folder = h.dir.path() + QStringLiteral("/session");
        const nlohmann::json rec = sessionJson(folder)["runs"][0]["recording"];
        QCOMPARE(rec["complete"].get<bool>(), false);
        QCOMPARE(rec["received"].get<int>(), 25);
        const koopman::Session session = koopman::loadSession(folder.toStdString());
        const koopman::Run& run = session.runs.front();
        QCOMPARE(run.samples(), koopman::Index(25));
        const auto sent = messagesTagged(h.log(), "tx", MessageKind::Sample);
        QCOMPARE(sent.size(), size_t(25));
        for (koopman::Index k = 0; k < 25; ++k)
            QCOMPARE(run.y(k, 0), sent[static_cast<std::size_t>(k)].values[2]);
    }

    void corruptLinesCountedAndLostLinesBecomeGaps() {
        kw::serial::VirtualRigOptions options;
        options.speed = 20;
        options.corruptEvery = 7; // S lines n = 7, 14, … (k = n − 1)
        options.dropEvery = 11;   // S lines n = 11, 22, …
        kwtest::RigHarness h(options);
        QVERIFY(h.record(h.plan(6.0, 2.0, 5)));
        const auto& out = h.recorder->outcome();
        QVERIFY2(out.complete, out.reason.c_str());

        // The samples lost before k = 60, by k.
        std::vector<std::uint32_t> lost;
        for (std::uint32_t n = 1; n <= 60; ++n)
            if (n % 11 == 0 || n % 7 == 0)
                lost.push_back(n - 1);
        std::size_t corrupt = 0;
        for (std::uint32_t n = 1; n <= 60; ++n)
            corrupt += (n % 7 == 0 && n % 11 != 0) ? 1 : 0;
        QCOMPARE(out.counts.malformed, corrupt);
        QCOMPARE(out.counts.dropped, lost.size());
        QCOMPARE(out.counts.received, 60 - lost.size());

        // Gaps: the row after which samples are missing; losses back to back (k = 20, 21 and
        // 54, 55) make one gap.
        std::vector<std::size_t> gaps;
        for (std::size_t i = 0; i < lost.size(); ++i)
            if (i == 0 || lost[i - 1] + 1 != lost[i])
                gaps.push_back(lost[i] - 1 - i);
        QCOMPARE(out.gaps, gaps);

        const QString folder = h.dir.path() + QStringLiteral("/session");
        const koopman::Session session = koopman::loadSession(folder.toStdString());
        const koopman::Run& run = session.runs.front();
        QCOMPARE(run.gaps, gaps);
        QCOMPARE(run.samples(), koopman::Index(60 - lost.size()));
        // Rows hold exactly the samples that arrived whole, in order; never a lost k.
        const auto sent = messagesTagged(h.log(), "tx", MessageKind::Sample);
        for (koopman::Index r = 0; r < run.samples(); ++r) {
            QCOMPARE(run.t(r), sent[static_cast<std::size_t>(r)].tMs / 1000.0);
            QCOMPARE(run.y(r, 0), sent[static_cast<std::size_t>(r)].values[2]);
        }
        checkAppliedDutiesFollowCommands(h.log(), 51.2);
        const nlohmann::json rec = sessionJson(folder)["runs"][0]["recording"];
        QCOMPARE(rec["malformed"].get<std::size_t>(), corrupt);
        QCOMPARE(rec["dropped"].get<std::size_t>(), lost.size());
    }

    void noRigOnThePortFailsWithOneLine() {
        kw::serial::RecordingPlan plan;
        plan.session = "/nonexistent-kw/session";
        plan.run = "x";
        plan.duration = 1;
        kw::serial::Recorder recorder(plan, std::make_unique<kw::serial::SerialPortTransport>(
                                                QStringLiteral("/dev/does-not-exist-kw")));
        QSignalSpy spy(&recorder, &kw::serial::Recorder::finished);
        recorder.start();
        QVERIFY(spy.count() == 1 || spy.wait(2000));
        QVERIFY(!recorder.outcome().complete);
        QVERIFY(!recorder.outcome().runCreated);
        QVERIFY2(recorder.outcome().reason.find("does-not-exist-kw") != std::string::npos,
                 recorder.outcome().reason.c_str());
    }
};

QTEST_GUILESS_MAIN(RecorderPtyTest)
#include "RecorderPtyTest.moc"
