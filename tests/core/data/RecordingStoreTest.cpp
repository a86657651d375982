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
