// koopman-cli control --port as a user runs it (docs/control.md "On a rig over a serial port"):
// `koopman-cli rig --virtual soft2d --pty` at real time in one process, `control --port` on its
// pty in another, with a KLM fitted on a soft2d excitation session. The run takes its duration
// in wall time, every U k+1 reached the rig before its sample k+1 (the duties the rig reports
// are the ones sent), the session opens with the run, its ref_ aux column and its control
// entry, the tracking NRMSE printed is the one of the run file, and the rig's last command is
// SAFE. A sample the rig withholds is a gap, and the input is held until ζ_k is whole again
// (no solve from a state with a hole in it). Ctrl-C ends a run with SAFE, the run kept as far as it went (exit 1). A model whose
// channels are not the rig's is refused before START, naming the channel.
#include "CliRunner.h"
#include "TestSupport.h"

#include "koopman/data/SessionIo.h"
#include "koopman/protocol/FrameParser.h"

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include "RigProcess.h"

#include <QtTest>

#include <nlohmann/json.hpp>

#include <cmath>
#include <csignal>
#include <fstream>
#include <map>
#include <sstream>

#include <sys/types.h>

namespace {
const QString kCli = QStringLiteral(KW_BIN_DIR "/koopman-cli");

/// The rig at real time (speed 1): the controller's timing is what these tests are about.
struct RealTimeRig : kwtest::RigProcess {
    bool start(const QString& logPath) { return kwtest::RigProcess::start(kCli, logPath); }
};

/// The commands the rig received (`rx` lines of its log), parsed.
std::vector<koopman::protocol::Message> received(const QString& log) {
    std::vector<koopman::protocol::Message> out;
    QFile f(log);
    if (!f.open(QIODevice::ReadOnly))
        return out;
    for (const QByteArray& raw : f.readAll().split('\n')) {
        if (!raw.startsWith("rx "))
            continue;
        koopman::protocol::Rejection why{};
        if (auto m = koopman::protocol::FrameParser::parseLine(raw.mid(3).toStdString(), &why))
            out.push_back(*m);
    }
    return out;
}

nlohmann::json readJson(const QString& path) {
    std::ifstream in(path.toStdString());
    return nlohmann::json::parse(in);
}

} // namespace

class ControlPortCliTest : public QObject {
    Q_OBJECT

    QTemporaryDir dir_;
    QString model_, reference_;
    std::vector<double> referenceAngles_; ///< r_k of reference_

    QString path(const QString& name) const { return dir_.filePath(name); }

private slots:
    void initTestCase() {
        QVERIFY(dir_.isValid());
        // A KLM as in docs/control.md (monomial, degree 2, d = 1), on a shorter excitation.
        const QString session = path(QStringLiteral("excitation"));
        const kwtest::CliRun sim = kwtest::runKoopmanCli(
            {QStringLiteral("simulate"), QStringLiteral("soft2d"), QStringLiteral("--samples"),
             QStringLiteral("3000"), QStringLiteral("--out"), session},
            60000, false);
        QVERIFY2(sim.exitCode == 0, qPrintable(sim.err));
        model_ = path(QStringLiteral("klm.json"));
        const kwtest::CliRun fit = kwtest::runKoopmanCli(
            {QStringLiteral("fit"), session, QStringLiteral("--model"), QStringLiteral("linear"),
             QStringLiteral("--basis"), QStringLiteral("monomial"), QStringLiteral("--degree"),
             QStringLiteral("2"), QStringLiteral("--save"), model_});
        QVERIFY2(fit.exitCode == 0, qPrintable(fit.err));
        // The shipped steps from t = 8 s on, re-timed from 0: its first step (30 -> 60 deg, at
        // 10 s in the file) comes 2 s into a 6 s run, so the run has something to track.
        std::ifstream in(KW_SOURCE_DIR "/resources/references/soft2d-steps.csv");
        QVERIFY(in.good());
        std::string line;
        std::getline(in, line);
        QCOMPARE(line, std::string("t,angle"));
        std::vector<double> angles;
        while (std::getline(in, line))
            angles.push_back(std::stod(line.substr(line.find(',') + 1)));
        QVERIFY(angles.size() > 200);
        referenceAngles_.assign(angles.begin() + 80, angles.end());
        reference_ = path(QStringLiteral("steps-from-8s.csv"));
        std::ofstream out(reference_.toStdString());
        out << "t,angle\n";
        for (std::size_t k = 0; k < referenceAngles_.size(); ++k) {
            std::ostringstream row;
            row << static_cast<double>(k) / 10.0 << ',' << referenceAngles_[k] << '\n';
            out << row.str();
        }
        QCOMPARE(referenceAngles_[19], 30.0);
        QCOMPARE(referenceAngles_[20], 60.0);
    }

    void controlsTheRigInRealTime() {
        RealTimeRig rig;
        const QString log = path(QStringLiteral("rig.log"));
        QVERIFY(rig.start(log));
        const QString session = path(QStringLiteral("control"));
        QElapsedTimer wall;
        wall.start();
        const kwtest::CliRun r = kwtest::runKoopmanCli(
            {QStringLiteral("control"), model_, QStringLiteral("--port"), rig.port,
             QStringLiteral("--reference"), reference_, QStringLiteral("--session"), session,
             QStringLiteral("--run"), QStringLiteral("live"), QStringLiteral("--duration"),
             QStringLiteral("6"), QStringLiteral("--settle"), QStringLiteral("0"),
             QStringLiteral("--json")},
            30000);
        const double seconds = static_cast<double>(wall.elapsed()) / 1000.0;
        QVERIFY(!r.crashed && !r.timedOut);
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        // Real time, paced by the rig's clock: 60 samples of 0.1 s take about 6 s.
        QVERIFY2(seconds > 5.5 && seconds < 12.0, qPrintable(QString::number(seconds)));

        const nlohmann::json out = nlohmann::json::parse(r.out.toStdString());
        QCOMPARE(out.at("status").get<std::string>(), std::string("ok"));
        QCOMPARE(out.at("samples").get<int>(), 60);
        QCOMPARE(out.at("late_solves").get<int>(), 0);
        for (const char* key : {"median", "p99", "max"}) {
            const double ms = out.at("solve_ms").at(key).get<double>();
            QVERIFY2(std::isfinite(ms) && ms > 0.0 && ms < 50.0, key);
        }
        QVERIFY(out.at("solve_ms").at("median").get<double>() <=
                out.at("solve_ms").at("p99").get<double>());
        const double nrmse = out.at("tracking_nrmse").get<double>();
        QVERIFY(std::isfinite(nrmse));
        QCOMPARE(out.at("tracking_nrmse_per_output").size(), std::size_t(1));
        qInfo("60 samples in %.2f s wall: tracking NRMSE %.4f, solve ms median %.3f p99 %.3f "
              "max %.3f, late %d",
              seconds, nrmse, out.at("solve_ms").at("median").get<double>(),
              out.at("solve_ms").at("p99").get<double>(),
              out.at("solve_ms").at("max").get<double>(), out.at("late_solves").get<int>());

        // The session opens with the run: the reference beside what it asked for.
        const koopman::Session s = koopman::loadSession(session.toStdString());
        QCOMPARE(s.runs.size(), std::size_t(1));
        const koopman::Run& run = s.runs[0];
        QVERIFY2(run.problem.empty(), run.problem.c_str());
        QCOMPARE(run.role, koopman::RunRole::Test);
        QCOMPARE(s.aux.size(), std::size_t(2));
        QCOMPARE(s.aux[1].name, std::string("ref_angle"));
        QCOMPARE(run.t.size(), koopman::Index(60));
        for (koopman::Index k = 0; k < run.t.size(); ++k)
            QCOMPARE(run.aux(k, 1), referenceAngles_[std::size_t(k)]);

        // The tracking NRMSE printed is METHOD.md §10's over the recorded file (settle 0).
        double se = 0.0, lo = INFINITY, hi = -INFINITY;
        for (koopman::Index k = 0; k < run.t.size(); ++k) {
            const double e = run.y(k, 0) - run.aux(k, 1);
            se += e * e;
            lo = std::min(lo, run.aux(k, 1));
            hi = std::max(hi, run.aux(k, 1));
        }
        KW_EXPECT_NEAR(nrmse, std::sqrt(se / double(run.t.size())) / (hi - lo), 1e-9);
        // It follows the step: over the last second (t >= 5 s, 3 s after the step to 60 deg)
        // the angle is within 5 deg of it.
        for (koopman::Index k = 50; k < run.t.size(); ++k)
            QVERIFY2(std::abs(run.y(k, 0) - 60.0) < 5.0, qPrintable(QString::number(run.y(k, 0))));

        // The recording entry says it was a control run, with its files and weights.
        const nlohmann::json entry =
            readJson(session + QStringLiteral("/session.json")).at("runs").at(0).at("recording");
        QCOMPARE(entry.at("kind").get<std::string>(), std::string("control"));
        QCOMPARE(entry.at("complete").get<bool>(), true);
        const nlohmann::json& control = entry.at("control");
        QCOMPARE(control.at("model").get<std::string>(), model_.toStdString());
        QCOMPARE(control.at("reference").get<std::string>(), reference_.toStdString());
        QVERIFY(control.at("rig").get<std::string>().find("real time") != std::string::npos);
        QCOMPARE(control.at("horizon").get<int>(), 10);
        QCOMPARE(control.at("q").at(0).get<double>(), 1.0);
        QCOMPARE(control.at("r").at(0).get<double>(), 0.01);
        QCOMPARE(control.at("s").at(0).get<double>(), 1.0);
        QCOMPARE(control.at("budget").get<double>(), 0.05);
        KW_EXPECT_NEAR(control.at("tracking_nrmse").get<double>(), nrmse, 1e-12);
        QCOMPARE(control.at("late_solves").get<int>(), 0);

        // Every U k reached the rig before its tick k: the duties it reports applying during
        // sample k are the ones the controller sent for k (the protocol's 6 significant digits).
        const std::vector<koopman::protocol::Message> rx = received(log);
        std::map<std::uint64_t, double> sent;
        for (const auto& m : rx)
            if (m.kind == koopman::protocol::MessageKind::Update)
                sent[m.k] = m.values.at(0);
        QCOMPARE(sent.size(), std::size_t(60)); // U 0 … U 59: sample 59 ends the run (STOP)
        bool moved = false;
        for (koopman::Index k = 0; k < run.t.size(); ++k) {
            QVERIFY(sent.count(std::uint64_t(k)));
            KW_EXPECT_NEAR(run.u(k, 0), sent[std::uint64_t(k)], 1e-3);
            moved = moved || std::abs(run.u(k, 0) - run.u(0, 0)) > 1.0;
        }
        QVERIFY(moved); // the controller drove the rig, not a rest duty held throughout
        QVERIFY(!rx.empty());
        QCOMPARE(rx.back().kind, koopman::protocol::MessageKind::Safe);
    }

    void holdsTheInputOverADroppedSample() {
        // `--drop-every 7` withholds S 6, 13, 20, 27, 34: no U k+1 follows a withheld S k, and
        // at the next S k+1 ζ_{k+1} lacks y_k (d = 1), so U k+2 is the duty the rig applied
        // during k+1 — U k, which the rig kept applying — bit for bit.
        RealTimeRig rig;
        const QString log = path(QStringLiteral("drop-rig.log"));
        rig.process.start(kCli, {QStringLiteral("rig"), QStringLiteral("--virtual"),
                                 QStringLiteral("soft2d"), QStringLiteral("--pty"),
                                 QStringLiteral("--drop-every"), QStringLiteral("7"),
                                 QStringLiteral("--log"), log});
        QVERIFY(rig.process.waitForStarted(5000));
        for (int i = 0; i < 100 && !rig.process.canReadLine(); ++i)
            rig.process.waitForReadyRead(50);
        rig.port = QString::fromLocal8Bit(rig.process.readLine()).trimmed();
        QVERIFY(rig.port.startsWith(QStringLiteral("/dev/")));
        const QString session = path(QStringLiteral("dropped"));
        const kwtest::CliRun r = kwtest::runKoopmanCli(
            {QStringLiteral("control"), model_, QStringLiteral("--port"), rig.port,
             QStringLiteral("--reference"), reference_, QStringLiteral("--session"), session,
             QStringLiteral("--run"), QStringLiteral("gaps"), QStringLiteral("--duration"),
             QStringLiteral("3.5"), QStringLiteral("--settle"), QStringLiteral("0"),
             QStringLiteral("--json")},
            30000);
        QVERIFY2(r.exitCode == 0, qPrintable(r.err));
        const nlohmann::json out = nlohmann::json::parse(r.out.toStdString());
        QCOMPARE(out.at("late_solves").get<int>(), 0);
        const koopman::Session s = koopman::loadSession(session.toStdString());
        const koopman::Run& run = s.runs.at(0);
        std::vector<bool> recorded(35, false);
        std::map<std::uint64_t, double> applied;
        for (koopman::Index i = 0; i < run.t.size(); ++i) {
            const auto k = static_cast<std::uint64_t>(std::lround(run.t(i) * 10.0));
            recorded.at(k) = true;
            applied[k] = run.u(i, 0);
        }
        QCOMPARE(out.at("samples").get<koopman::Index>(), run.t.size());
        std::map<std::uint64_t, double> sent;
        for (const auto& m : received(log))
            if (m.kind == koopman::protocol::MessageKind::Update)
                sent[m.k] = m.values.at(0);
        int held = 0;
        for (std::uint64_t k = 1; k + 2 < recorded.size(); ++k) {
            if (recorded[k] || !recorded[k + 1] || !recorded[k - 1])
                continue;
            QVERIFY2(!sent.count(k + 1), "no U k+1 without S k");
            QVERIFY(sent.count(k + 2));
            QCOMPARE(sent[k + 2], sent[k]);
            QCOMPARE(sent[k + 2], applied[k + 1]);
            ++held;
        }
        QCOMPARE(held, 4); // k = 6, 13, 20, 27
        // Around the step (k = 20 withheld, the arm moving) the solves do move the input.
        QVERIFY(std::abs(sent.at(23) - sent.at(22)) > 0.5);
    }

    void ctrlCLeavesTheRigSafeAndTheRunKept() {
        RealTimeRig rig;
        const QString log = path(QStringLiteral("interrupted-rig.log"));
        QVERIFY(rig.start(log));
        const QString session = path(QStringLiteral("interrupted"));
        QProcess control;
        control.start(kCli, {QStringLiteral("control"), model_, QStringLiteral("--port"),
                             rig.port, QStringLiteral("--reference"), reference_,
                             QStringLiteral("--session"), session, QStringLiteral("--run"),
                             QStringLiteral("cut"), QStringLiteral("--settle"),
                             QStringLiteral("0"), QStringLiteral("--json"),
                             QStringLiteral("--plugin-dir"), QStringLiteral(KW_PLUGIN_DIR)});
        QVERIFY(control.waitForStarted(5000));
        QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(session + QStringLiteral("/runs/cut.csv")), 5000);
        QTest::qWait(1500); // about 15 samples in
        ::kill(static_cast<pid_t>(control.processId()), SIGINT);
        QVERIFY(control.waitForFinished(10000));
        QCOMPARE(control.exitStatus(), QProcess::NormalExit);
        QCOMPARE(control.exitCode(), 1);
        QVERIFY(control.readAllStandardError().contains("interrupted (SIGINT)"));
        const nlohmann::json out = nlohmann::json::parse(control.readAllStandardOutput());
        QVERIFY(out.at("status").get<std::string>().rfind("incomplete", 0) == 0);

        const koopman::Session s = koopman::loadSession(session.toStdString());
        QCOMPARE(s.runs.size(), std::size_t(1));
        const nlohmann::json entry =
            readJson(session + QStringLiteral("/session.json")).at("runs").at(0).at("recording");
        QCOMPARE(entry.at("complete").get<bool>(), false);
        QCOMPARE(entry.at("kind").get<std::string>(), std::string("control"));
        const koopman::Index rows = s.runs[0].samples();
        QVERIFY(rows > 5 && rows < 40);
        QCOMPARE(out.at("samples").get<koopman::Index>(), rows);
        QCOMPARE(entry.at("received").get<koopman::Index>(), rows);
        QVERIFY(entry.at("control").contains("tracking_nrmse"));
        rig.process.terminate();
        rig.process.waitForFinished(5000);
        const std::vector<koopman::protocol::Message> rx = received(log);
        QVERIFY(!rx.empty());
        QCOMPARE(rx.back().kind, koopman::protocol::MessageKind::Safe);
    }

    void refusesAModelOfAnotherRig() {
        // The same model with its output renamed: the rig's is 'angle'.
        nlohmann::json saved = readJson(model_);
        saved["outputs"][0]["name"] = "bend";
        const QString other = path(QStringLiteral("bend-model.json"));
        std::ofstream(other.toStdString()) << saved.dump();
        const QString reference = path(QStringLiteral("bend-reference.csv"));
        std::ofstream(reference.toStdString()) << "t,bend\n0,30\n0.1,30\n0.2,30\n";

        RealTimeRig rig;
        const QString log = path(QStringLiteral("refused-rig.log"));
        QVERIFY(rig.start(log));
        const QString session = path(QStringLiteral("refused"));
        const kwtest::CliRun r = kwtest::runKoopmanCli(
            {QStringLiteral("control"), other, QStringLiteral("--port"), rig.port,
             QStringLiteral("--reference"), reference, QStringLiteral("--session"), session,
             QStringLiteral("--run"), QStringLiteral("refused"), QStringLiteral("--duration"),
             QStringLiteral("2")},
            30000);
        QVERIFY(!r.crashed && !r.timedOut);
        QCOMPARE(r.exitCode, 2);
        const QString last = r.errLines().isEmpty() ? QString() : r.errLines().back();
        QVERIFY2(last.contains(QStringLiteral("output channel 1")) &&
                     last.contains(QStringLiteral("'bend'")) &&
                     last.contains(QStringLiteral("'angle'")),
                 qPrintable(r.err));
        QVERIFY2(!QDir(session).exists(), "nothing is written for a refused rig");
        rig.process.terminate();
        rig.process.waitForFinished(5000);
        const std::vector<koopman::protocol::Message> rx = received(log);
        QVERIFY(!rx.empty());
        for (const auto& m : rx)
            QVERIFY2(m.kind != koopman::protocol::MessageKind::Start &&
                         m.kind != koopman::protocol::MessageKind::Update,
                     "the rig was never started or driven");
        QCOMPARE(rx.back().kind, koopman::protocol::MessageKind::Safe);
    }
};

QTEST_GUILESS_MAIN(ControlPortCliTest)
#include "ControlPortCliTest.moc"
