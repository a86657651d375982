// The recorder's store (core/data): a recorded run's CSV is the session writer's CSV, byte for
// byte, for the same samples; the run is in session.json, incomplete, from the first moment;
// gaps and counts reach session.json; nothing existing is ever overwritten.
#include "TestSupport.h"

#include "koopman/Error.h"
#include "koopman/data/RecordingStore.h"
#include "koopman/data/SessionIo.h"

#include <QTemporaryDir>

#include <fstream>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using koopman::RecordingCounts;
using koopman::RecordingSource;
using koopman::RecordingStore;
using koopman::checkRecordingRunName;

namespace {

std::string readAll(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

nlohmann::json recordingOf(const fs::path& folder) {
    return nlohmann::json::parse(readAll(folder / "session.json"))["runs"][0]["recording"];
}

RecordingSource twoInputRig() {
    RecordingSource s;
    s.rigName = "bench";
    s.rigLine = "RIG proto=1 name=bench ts=0.1 inputs=2 pressures=1 outputs=1";
    s.description = "a test rig";
    s.samplePeriod = 0.1;
    s.inputs = {{"d1", "counts"}, {"d2", "counts"}};
    s.outputs = {{"angle", "deg"}};
    s.aux = {{"p1", "kPa"}};
    return s;
}

// Samples whose shortest text is awkward: binary fractions, tiny and huge magnitudes, -0.
struct Sample {
    double t;
    std::vector<double> u, y, aux;
};
std::vector<Sample> awkwardSamples() {
    std::vector<Sample> s;
    for (int k = 0; k < 12; ++k) {
        const double t = k * 0.1;
        s.push_back({t,
                     {51.2 + 0.1 * k, 1.0 / (k + 3)},
                     {k == 4 ? -0.0 : 1e-7 * k - 0.3},
                     {k == 7 ? 1.5e300 : 0.1 + 0.2 * k}});
    }
    return s;
}

} // namespace

class RecordingStoreTest : public QObject {
    Q_OBJECT
private slots:
    void recordedRunIsTheSessionWritersRun() {
        QTemporaryDir dir;
        const fs::path recorded = fs::path(dir.path().toStdString()) / "recorded";
        const std::vector<Sample> samples = awkwardSamples();
        {
            RecordingStore store(recorded, "r1", koopman::RunRole::Train, twoInputRig(),
                                 "2026-01-01T00:00:00Z");
            for (const Sample& s : samples)
                store.appendRow(s.t, s.u, s.y, s.aux);
            QCOMPARE(store.rowsWritten(), samples.size());
            RecordingCounts counts;
            counts.received = samples.size();
            store.finish(true, {}, counts);
        }

        // The same samples as a session in memory, saved by the session writer.
        koopman::Session session;
        session.name = "saved";
        session.samplePeriod = 0.1;
        session.inputs = twoInputRig().inputs;
        session.outputs = twoInputRig().outputs;
        session.aux = twoInputRig().aux;
        koopman::Run run;
        run.name = "r1";
        const auto k = static_cast<koopman::Index>(samples.size());
        run.t.resize(k);
        run.u.resize(k, 2);
        run.y.resize(k, 1);
        run.aux.resize(k, 1);
        for (koopman::Index r = 0; r < k; ++r) {
            const Sample& s = samples[static_cast<std::size_t>(r)];
            run.t(r) = s.t;
            run.u(r, 0) = s.u[0];
            run.u(r, 1) = s.u[1];
            run.y(r, 0) = s.y[0];
            run.aux(r, 0) = s.aux[0];
        }
        session.runs.push_back(run);
        const fs::path saved = fs::path(dir.path().toStdString()) / "saved";
        koopman::saveSession(session, saved);

        const std::string recordedCsv = readAll(recorded / "runs" / "r1.csv");
        QVERIFY(!recordedCsv.empty());
        QCOMPARE(recordedCsv, readAll(saved / "runs" / "r1.csv"));
        QCOMPARE(recordedCsv.substr(0, recordedCsv.find('\n')), std::string("t,d1,d2,angle,p1"));

        // And the recorded session, loaded and written back, is the same bytes again.
        const koopman::Session loaded = koopman::loadSession(recorded);
        QCOMPARE(loaded.runs.size(), std::size_t(1));
        QCOMPARE(loaded.runs[0].samples(), k);
        QCOMPARE(loaded.runs[0].aux(7, 0), 1.5e300);
        QVERIFY(std::signbit(loaded.runs[0].y(4, 0)));
        const fs::path again = fs::path(dir.path().toStdString()) / "again.csv";
        koopman::writeRunCsv(loaded, loaded.runs[0], again);
        QCOMPARE(readAll(again), recordedCsv);
    }

    void runIsOnRecordIncompleteFromTheStart() {
        QTemporaryDir dir;
        const fs::path folder = fs::path(dir.path().toStdString()) / "arm";
        RecordingStore store(folder, "live", koopman::RunRole::Test, twoInputRig(),
                             "2026-01-01T00:00:00Z");
        QVERIFY(store.createdSession());
        QCOMPARE(store.csvPath(), folder / "runs" / "live.csv");
        nlohmann::json rec = recordingOf(folder);
        QCOMPARE(rec["complete"].get<bool>(), false);
        QCOMPARE(rec["received"].get<int>(), 0);
        QCOMPARE(rec["rig"].get<std::string>(), twoInputRig().rigLine);
        // Opens while empty (an incomplete recording may have no sample yet).
        QCOMPARE(koopman::loadSession(folder).runs[0].samples(), koopman::Index(0));

        const std::vector<Sample> samples = awkwardSamples();
        for (std::size_t i = 0; i < 5; ++i)
            store.appendRow(samples[i].t, samples[i].u, samples[i].y, samples[i].aux);
        RecordingCounts counts{5, 2, 1, 3};
        store.update({2}, counts);
        rec = recordingOf(folder);
        QCOMPARE(rec["complete"].get<bool>(), false);
        QCOMPARE(rec["received"].get<int>(), 5);
        QCOMPARE(rec["dropped"].get<int>(), 2);
        QCOMPARE(rec["duplicates"].get<int>(), 1);
        QCOMPARE(rec["malformed"].get<int>(), 3);
        // Every row is on disk as it is appended, before the run ends.
        const koopman::Session midway = koopman::loadSession(folder);
        QCOMPARE(midway.runs[0].samples(), koopman::Index(5));
        QCOMPARE(midway.runs[0].gaps, std::vector<std::size_t>{2});
        QVERIFY(midway.runs[0].role == koopman::RunRole::Test);

        store.finish(false, {2}, counts);
        QCOMPARE(recordingOf(folder)["complete"].get<bool>(), false);
        const nlohmann::json root = nlohmann::json::parse(readAll(folder / "session.json"));
        QCOMPARE(root["rig"]["kind"].get<std::string>(), std::string("serial-rig"));
        QCOMPARE(root["rig"]["name"].get<std::string>(), std::string("bench"));
        QCOMPARE(root["sample_period"].get<double>(), 0.1);
    }

    void secondRunJoinsTheSession() {
        QTemporaryDir dir;
        const fs::path folder = fs::path(dir.path().toStdString()) / "arm";
        const Sample s = awkwardSamples()[1];
        for (const char* name : {"a", "b"}) {
            RecordingStore store(folder, name, koopman::RunRole::Train, twoInputRig(), "now");
            store.appendRow(s.t, s.u, s.y, s.aux);
            store.finish(true, {}, RecordingCounts{1, 0, 0, 0});
        }
        const koopman::Session session = koopman::loadSession(folder);
        QCOMPARE(session.runs.size(), std::size_t(2));
        QCOMPARE(session.runs[1].name, std::string("b"));
        QCOMPARE(session.runs[0].extra["recording"]["complete"].get<bool>(), true);
    }

    void neverOverwritesAndNamesWhatIsWrong() {
        QTemporaryDir dir;
        const fs::path folder = fs::path(dir.path().toStdString()) / "arm";
        { RecordingStore first(folder, "r1", koopman::RunRole::Train, twoInputRig(), "now"); }
        const auto refused = [&](const std::string& run, const RecordingSource& source,
                                 const std::string& words) {
            try {
                RecordingStore store(folder, run, koopman::RunRole::Train, source, "now");
            } catch (const koopman::InputError& e) {
                const std::string what = e.what();
                QVERIFY2(what.find(words) != std::string::npos, what.c_str());
                return;
            }
            QFAIL(("accepted run '" + run + "'").c_str());
        };
        refused("r1", twoInputRig(), "a run named 'r1' exists already");
        std::ofstream(folder / "runs" / "stray.csv") << "t\n";
        refused("stray", twoInputRig(), "stray.csv exists already");
        refused("a/b", twoInputRig(), "run name 'a/b' may hold only");
        refused("", twoInputRig(), "run name");
        refused("..", twoInputRig(), "is not a file name");
        RecordingSource other = twoInputRig();
        other.outputs = {{"angle", "rad"}};
        refused("r2", other, "outputs (angle [deg]) are not the rig's (angle [rad])");
        other = twoInputRig();
        other.samplePeriod = 0.05;
        refused("r2", other, "sample_period 0.1 s is not the rig's ts=0.05");
        // The refusals touched nothing: one run, still there.
        QCOMPARE(koopman::loadSession(folder).runs.size(), std::size_t(1));
        QVERIFY(!fs::exists(folder / "runs" / "r2.csv"));
    }

    // Issue 12: two recorders on one session each rewrote session.json from their own copy, so
    // one run was left `complete: false, received: 0` (or lost) every time. Interleaved here
    // in the order that lost it: A starts, B starts, A updates and ends, B ends.
    void twoRecordersOnOneSessionKeepEachOthersRuns() {
        QTemporaryDir dir;
        const fs::path folder = fs::path(dir.path().toStdString()) / "arm";
        const std::vector<Sample> samples = awkwardSamples();
        RecordingStore a(folder, "a", koopman::RunRole::Train, twoInputRig(), "now");
        RecordingStore b(folder, "b", koopman::RunRole::Test, twoInputRig(), "now");
        QVERIFY(a.createdSession());
        QVERIFY(!b.createdSession());
        for (std::size_t i = 0; i < samples.size(); ++i) {
            a.appendRow(samples[i].t, samples[i].u, samples[i].y, samples[i].aux);
            if (i < 7)
                b.appendRow(samples[i].t, samples[i].u, samples[i].y, samples[i].aux);
        }
        a.update({3}, RecordingCounts{12, 1, 0, 0});
        b.update({}, RecordingCounts{7, 0, 0, 0});
        a.finish(true, {3}, RecordingCounts{12, 1, 0, 0});
        b.finish(true, {}, RecordingCounts{7, 0, 0, 0});
        const koopman::Session s = koopman::loadSession(folder);
        QCOMPARE(s.runs.size(), std::size_t(2));
        QCOMPARE(s.runs[0].name, std::string("a"));
        QCOMPARE(s.runs[1].name, std::string("b"));
        QCOMPARE(s.runs[0].samples(), koopman::Index(12));
        QCOMPARE(s.runs[1].samples(), koopman::Index(7));
        QCOMPARE(s.runs[0].gaps, std::vector<std::size_t>{3});
        QVERIFY(s.runs[1].role == koopman::RunRole::Test);
        for (const auto& [run, received] : {std::pair{0, 12}, std::pair{1, 7}}) {
            const nlohmann::json& rec = s.runs[static_cast<std::size_t>(run)].extra["recording"];
            QCOMPARE(rec["complete"].get<bool>(), true);
            QCOMPARE(rec["received"].get<int>(), received);
            QCOMPARE(rec["on_disk"].get<int>(), received);
        }
        // Keys someone else added meanwhile survive the merge.
        {
            nlohmann::json j = nlohmann::json::parse(readAll(folder / "session.json"));
            j["note"] = "added by hand";
            std::ofstream(folder / "session.json") << j.dump(2);
        }
        RecordingStore c(folder, "c", koopman::RunRole::Train, twoInputRig(), "now");
        c.finish(false, {}, RecordingCounts{}, "stopped before the first sample");
        const nlohmann::json j = nlohmann::json::parse(readAll(folder / "session.json"));
        QCOMPARE(j["note"].get<std::string>(), std::string("added by hand"));
        QCOMPARE(j["runs"].size(), std::size_t(3));
        QCOMPARE(j["runs"][2]["recording"]["reason"].get<std::string>(),
                 std::string("stopped before the first sample"));
    }

    // A recorder killed with kill -9 could not give its reserve back; the next recording
    // deletes such a reserve, but never the one of a recorder still running (it holds an
    // flock on it).
    void staleReserveIsRemovedLiveOneKept() {
        QTemporaryDir dir;
        const fs::path folder = fs::path(dir.path().toStdString()) / "arm";
        RecordingStore live(folder, "live", koopman::RunRole::Train, twoInputRig(), "now");
        QVERIFY(fs::exists(folder / "runs" / ".live.reserve"));
        std::ofstream(folder / "runs" / ".killed.reserve") << std::string(16384, '\0');
        {
            RecordingStore next(folder, "next", koopman::RunRole::Train, twoInputRig(), "now");
            QVERIFY(!fs::exists(folder / "runs" / ".killed.reserve"));
            QVERIFY(fs::exists(folder / "runs" / ".live.reserve"));
            QVERIFY(fs::exists(folder / "runs" / ".next.reserve"));
            next.finish(true, {}, RecordingCounts{});
        }
        QVERIFY(!fs::exists(folder / "runs" / ".next.reserve"));
        QVERIFY(fs::exists(folder / "runs" / ".live.reserve"));
        live.finish(true, {}, RecordingCounts{});
        QVERIFY(!fs::exists(folder / "runs" / ".live.reserve"));
    }

    // Issue 12: `record` wrote its CSV through a runs/ symlink that leaves the session folder.
    void runsFolderLinkedOutsideIsRefused() {
        QTemporaryDir dir;
        const fs::path root(dir.path().toStdString());
        const fs::path folder = root / "arm";
        { RecordingStore first(folder, "r1", koopman::RunRole::Train, twoInputRig(), "now"); }
        fs::create_directory(root / "elsewhere");
        fs::rename(folder / "runs" / "r1.csv", root / "elsewhere" / "r1.csv");
        fs::remove(folder / "runs");
        fs::create_directory_symlink(root / "elsewhere", folder / "runs");
        const std::string before = readAll(folder / "session.json");
        try {
            RecordingStore store(folder, "r2", koopman::RunRole::Train, twoInputRig(), "now");
            QFAIL("recorded through a runs/ link outside the session");
        } catch (const koopman::InputError& e) {
            const std::string what = e.what();
            QVERIFY2(what.find("outside the session folder") != std::string::npos, e.what());
            QVERIFY2(what.find((folder / "runs").generic_string()) != std::string::npos, e.what());
        }
        QVERIFY(!fs::exists(root / "elsewhere" / "r2.csv"));
        QCOMPARE(readAll(folder / "session.json"), before);
        // A link that stays inside the folder is fine.
        fs::remove(folder / "runs");
        fs::create_directory(folder / "data");
        fs::create_directory_symlink("data", folder / "runs");
        RecordingStore inside(folder, "r3", koopman::RunRole::Train, twoInputRig(), "now");
        QVERIFY(fs::exists(folder / "data" / "r3.csv"));
    }

    // Issue 12: a 10,000-character run name gave a raw `filesystem error` and left an empty
    // folder. Refused by name; a store that fails leaves no folder or file it made.
    void badRunNameOrFailureLeavesNothingBehind() {
        QTemporaryDir dir;
        const fs::path root(dir.path().toStdString());
        for (const std::string& name : {std::string(10000, 'x'), std::string("tab\there"),
                                        std::string(101, 'y')}) {
            try {
                checkRecordingRunName(name);
                QFAIL("accepted a bad run name");
            } catch (const koopman::InputError& e) {
                const std::string what = e.what();
                QVERIFY2(what.size() < 200, e.what());
                QVERIFY2(what.find('\t') == std::string::npos, e.what());
            }
            QVERIFY_THROWS_EXCEPTION(koopman::InputError,
                                     RecordingStore(root / "new" / "deeper", name,
                                                    koopman::RunRole::Train, twoInputRig(), "now"));
        }
        koopman::checkRecordingRunName(std::string(100, 'z'));
        QVERIFY(!fs::exists(root / "new"));
        // A failure after the first folders were made (a folder name too long for the file
        // system, ENAMETOOLONG): what was made is removed again, the message names the folder.
        const fs::path tooLong = root / "made" / std::string(300, 'n') / "s";
        try {
            RecordingStore store(tooLong, "r", koopman::RunRole::Train, twoInputRig(), "now");
            QFAIL("created a folder with a 300-character name");
        } catch (const koopman::InputError& e) {
            QVERIFY2(std::string(e.what()).find("can not create the session folder") !=
                         std::string::npos,
                     e.what());
        }
        QVERIFY(!fs::exists(root / "made"));
    }

    void rowOfTheWrongWidthIsAProgrammingError() {
        QTemporaryDir dir;
        RecordingStore store(fs::path(dir.path().toStdString()) / "arm", "r",
                             koopman::RunRole::Train, twoInputRig(), "now");
        QVERIFY_THROWS_EXCEPTION(std::invalid_argument, store.appendRow(0.0, {1.0}, {2.0}, {3.0}));
        QCOMPARE(store.rowsWritten(), std::size_t(0));
    }
};

QTEST_GUILESS_MAIN(RecordingStoreTest)
#include "RecordingStoreTest.moc"
