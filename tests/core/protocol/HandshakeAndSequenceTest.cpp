// The handshake collector and the sample sequencer: what the recorder builds a run from.
#include "koopman/Error.h"
#include "koopman/protocol/FrameParser.h"
#include "koopman/protocol/FrameWriter.h"
#include "koopman/protocol/RigDescription.h"
#include "koopman/protocol/SampleSequencer.h"

#include <QtTest>

using namespace koopman::protocol;

namespace {
Message parsed(const std::string& payload) {
    Rejection why{};
    auto m = FrameParser::parseLine(frame(payload).substr(0, frame(payload).size() - 1), &why);
    if (!m)
        qFatal("test line rejected: %s", payload.c_str());
    return *m;
}
} // namespace

class HandshakeAndSequenceTest : public QObject {
    Q_OBJECT
private slots:
    void collectsSoft3dTable() {
        HandshakeCollector h;
        QVERIFY(!h.accept(parsed("CH in 1 stale x 0 1"))); // before RIG: ignored
        QVERIFY(!h.accept(parsed("RIG proto=1 name=soft3d ts=0.1 inputs=3 pressures=3 outputs=2")));
        for (int i = 1; i <= 3; ++i)
            QVERIFY(!h.accept(parsed("CH in " + std::to_string(i) + " d" + std::to_string(i) +
                                     " counts 51.2 102.4")));
        for (int i = 1; i <= 3; ++i)
            QVERIFY(!h.accept(parsed("CH p " + std::to_string(i) + " p" + std::to_string(i) +
                                     " kPa 0 100")));
        QVERIFY(!h.accept(parsed("CH out 1 x mm -50 50")));
        QVERIFY(!h.accept(parsed("CH out 2 y mm -50 50")));
        QVERIFY(h.accept(parsed("READY")));
        const RigDescription& d = h.description();
        QCOMPARE(d.sampleWidth(), size_t(8));
        QCOMPARE(d.inputs[2].name, std::string("d3"));
        QCOMPARE(d.outputs[1].name, std::string("y"));
        QCOMPARE(d.rigLine,
                 std::string("RIG proto=1 name=soft3d ts=0.1 inputs=3 pressures=3 outputs=2"));

        SampleValues v;
        QVERIFY(splitSample(d, parsed("S 0 0 1 2 3 4 5 6 7 8"), v));
        QCOMPARE(v.duties, (std::vector<double>{1, 2, 3}));
        QCOMPARE(v.pressures, (std::vector<double>{4, 5, 6}));
        QCOMPARE(v.outputs, (std::vector<double>{7, 8}));
        QVERIFY(!splitSample(d, parsed("S 0 0 1 2 3 4 5 6 7"), v));
    }

    void readyWithMissingChannelThrows() {
        HandshakeCollector h;
        h.accept(parsed("RIG proto=1 name=soft2d ts=0.1 inputs=1 pressures=1 outputs=1"));
        h.accept(parsed("CH in 1 duty counts 51.2 153.6"));
        QVERIFY_THROWS_EXCEPTION(koopman::InputError, h.accept(parsed("READY")));
    }

    void outOfOrderChannelThrows() {
        HandshakeCollector h;
        h.accept(parsed("RIG proto=1 name=soft2d ts=0.1 inputs=1 pressures=1 outputs=1"));
        QVERIFY_THROWS_EXCEPTION(koopman::InputError, h.accept(parsed("CH out 1 a deg 0 1")));
    }

    // Issue 12: ts=0 and MIN > MAX were dropped as malformed lines ("no rig answered HELLO"),
    // proto=2 and channel names the session can not hold were accepted.
    void badIdentityOrChannelIsRefusedWithItsReason() {
        const auto refusal = [](const std::vector<std::string>& lines) -> std::string {
            HandshakeCollector h;
            try {
                for (const std::string& l : lines)
                    h.accept(parsed(l));
            } catch (const koopman::InputError& e) {
                return e.what();
            }
            return "accepted";
        };
        const std::string rig = "RIG proto=1 name=r ts=0.1 inputs=1 pressures=0 outputs=1";
        QVERIFY(refusal({"RIG proto=2 name=r ts=0.1 inputs=1 pressures=0 outputs=1"})
                    .find("protocol version 2") != std::string::npos);
        QVERIFY(refusal({"RIG proto=1 name=r ts=0 inputs=1 pressures=0 outputs=1"})
                    .find("not a plausible sample period") != std::string::npos);
        QVERIFY(refusal({"RIG proto=1 name=r ts=0.0001 inputs=1 pressures=0 outputs=1"})
                    .find("not a plausible sample period") != std::string::npos);
        QVERIFY(refusal({rig, "CH in 1 d counts 2 1"}).find("MIN 2") != std::string::npos);
        QVERIFY(refusal({rig, "CH in 1 d counts 0 1", "CH out 1 d deg 0 1"})
                    .find("like channel in 1") != std::string::npos);
        QVERIFY(refusal({rig, "CH in 1 t counts 0 1"}).find("named 't'") != std::string::npos);
        QVERIFY(refusal({rig, "CH in 1 a,b counts 0 1"}).find("'a,b'") != std::string::npos);
        QCOMPARE(refusal({rig, "CH in 1 d counts 0 1", "CH out 1 y deg 0 1", "READY"}),
                 std::string("accepted"));
    }

    void sequencerCountsGapsAndDuplicates() {
        SampleSequencer s;
        const std::vector<std::uint32_t> ks{0, 1, 2, 5, 5, 3, 6, 9};
        std::vector<int> verdicts;
        for (auto k : ks)
            verdicts.push_back(int(s.next(k)));
        const int R = int(SampleVerdict::Record), D = int(SampleVerdict::Duplicate);
        QCOMPARE(verdicts, (std::vector<int>{R, R, R, R, D, D, R, R}));
        QCOMPARE(s.rows(), size_t(6));         // 0 1 2 5 6 9
        QCOMPARE(s.dropped(), size_t(4));      // 3 4 7 8
        QCOMPARE(s.duplicates(), size_t(2));   // the second 5, the late 3
        QCOMPARE(s.gaps(), (std::vector<std::size_t>{2, 4})); // after rows of k=2 and k=6
        QCOMPARE(s.expected(), std::uint64_t(10));
    }

    void lostFirstSamplesMakeNoGap() {
        SampleSequencer s;
        s.next(3);
        s.next(4);
        QCOMPARE(s.dropped(), size_t(3));
        QVERIFY(s.gaps().empty());
        QCOMPARE(s.rows(), size_t(2));
    }
};

QTEST_GUILESS_MAIN(HandshakeAndSequenceTest)
#include "HandshakeAndSequenceTest.moc"
