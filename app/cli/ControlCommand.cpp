// koopman-cli control: closed-loop Koopman MPC (METHOD.md §10, docs/control.md) on a built-in
// virtual rig in lock-step, or on a rig on a serial port in real time, the run recorded into a
// session. The loops are core's (koopman::runClosedLoop; koopman::ControlLoop inside the
// recorder's MpcInputPolicy); this file only reads the options and prints the outcome.
#include "cli/CliSupport.h"
#include "cli/Commands.h"
#include "cli/PortRecording.h"

#include "koopman/Error.h"
#include "koopman/control/ClosedLoop.h"
#include "koopman/data/RecordingStore.h"
#include "koopman/data/SafeInput.h"

#include "serial/MpcInputPolicy.h"
#include "serial/Recorder.h"

#include <QCommandLineParser>

#include <climits>
#include <cmath>
#include <cstdio>

namespace kwcli {

namespace {

void addControlOptions(QCommandLineParser& p) {
    addModelCommandArguments(
        p, QStringLiteral("control"),
        QStringLiteral(
            "Closed-loop Koopman MPC (METHOD.md section 10, docs/control.md) with a saved Koopman\n"
            "linear model (a bilinear one by one SQP step a sample) on a virtual rig, simulated\n"
            "in lock-step (as fast as it computes), or on a rig on a serial port (PROTOCOL.md) in\n"
            "real time: U k+1 is planned when S k arrives, from z_k stepped once through the\n"
            "model, and a solve over half of Ts is late. Each sample relifts from the measured\n"
            "outputs, plans N_p inputs within the rig's input range by a box-constrained QP\n"
            "(ALGLIB minqp) and applies the first. The run is\n"
            "recorded into a session (inputs applied, outputs measured, aux = pressures and the\n"
            "reference as ref_<output>); a new DIR becomes a control session of that rig.\n"
            "Weights are in the model's scaled units: Q = q I, R = r I, S = s I."));
    const ValueOptions add{p};
    add("virtual", "The virtual rig to control: soft2d or soft3d.", "RIG");
    add("port",
        "A rig on a serial port (a name or a path, e.g. /dev/ttyACM0 or a virtual rig's pty), "
        "controlled in real time. Exit 1: the run was cut short (kept, incomplete).",
        "PATH");
    add("baud", "Baud rate with --port (default 115200).", "B");
    add("reference", "REF.csv: header t,<output names>, one row per sample at the model's Ts.",
        "REF.csv");
    add("session", "Session folder the run is recorded into.", "DIR");
    add("run", "Name of the new run (its file: runs/NAME.csv).", "NAME");
    add("horizon", "Prediction horizon N_p in samples (default 10).", "NP");
    add("q", "Output weight q (default 1).", "Q");
    add("r", "Input weight r (default 0.01).", "R");
    add("s", "Input-rate weight s (default 1; smaller lets a three-chamber arm oscillate).", "S");
    add("settle", "Tracking NRMSE is scored from t >= SEC (default 10).", "SEC");
    add("duration",
        "Length of the run in seconds (default: the reference's; its last value is "
        "held past its end).",
        "SEC");
    add("seed", "Seed of the virtual rig's sensor noise (default 0).", "S");
    add("qp",
        "minqp algorithm: quickqp, bleic, dense-aul, dense-ipm (default: quickqp for a\n"
        "linear model, dense-ipm for a bilinear one; with --y-min/--y-max quickqp, which\n"
        "takes box constraints only, becomes dense-ipm).",
        "ALGO");
    add("y-min",
        "Output bounds, lowest: one value per output in its units, - for none. Soft: a\n"
        "plan widens them only where no input can keep them (docs/control.md).",
        "Y1,Y2,...");
    add("y-max", "Output bounds, highest: one value per output in its units, - for none.",
        "Y1,Y2,...");
    addJsonOption(p);
    addPluginDirOption(p);
}

nlohmann::json optionalNumber(const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json();
}

nlohmann::json outcomeJson(const koopman::ControlOutcome& o) {
    nlohmann::json per = nlohmann::json::array();
    for (const auto& v : o.perOutput)
        per.push_back(optionalNumber(v));
    return {{"tracking_nrmse", optionalNumber(o.trackingNrmse)},
            {"tracking_nrmse_per_output", per},
            {"samples", o.samples},
            {"solve_ms", {{"median", o.medianMs}, {"p99", o.p99Ms}, {"max", o.maxMs}}},
            {"late_solves", o.lateSolves},
            {"status", o.status}};
}

void printOutcome(const koopman::ControlOutcome& outcome, double settle, bool json) {
    if (json) {
        printJson(outcomeJson(outcome));
        return;
    }
    std::printf("tracking NRMSE %s over %lld samples from t >= %g s; solve ms median %.3f "
                "p99 %.3f max %.3f; %lld late of %lld -> %s\n",
                outcome.trackingNrmse ? std::to_string(*outcome.trackingNrmse).c_str() : "null",
                static_cast<long long>(outcome.scored), settle, outcome.medianMs, outcome.p99Ms,
                outcome.maxMs, static_cast<long long>(outcome.lateSolves),
                static_cast<long long>(outcome.solves), outcome.runFile.generic_string().c_str());
}

/// A rig on a serial port: the recorder (handshake, SAFE on every way out, watchdog, counts,
/// the store) with the MPC as its input source, on its own thread; Ctrl-C / SIGTERM end the run
/// with SAFE, the run kept as far as it went.
int runOnPort(const QString& port, int baud, kw::serial::MpcRunSpec spec,
              const koopman::ControlRunPlan& control, double duration, bool json) {
    kw::serial::RecordingPlan plan;
    plan.session = control.session;
    plan.run = control.run;
    plan.duration = duration;
    plan.role = koopman::RunRole::Test;
    auto policy = std::make_shared<kw::serial::MpcInputPolicy>(std::move(spec));
    plan.inputs = policy;
    const kw::serial::RecordingOutcome recorded =
        recordOnPort(plan, port, baud, QStringLiteral("control"));

    if (!recorded.runCreated)
        throw CliError(recorded.reason);
    koopman::ControlOutcome outcome = policy->outcome();
    outcome.runFile = recorded.runFile;
    outcome.status = recorded.complete ? "ok" : "incomplete: " + recorded.reason;
    printOutcome(outcome, policy->spec().settle, json);
    if (!recorded.complete) {
        printError(QStringLiteral("koopman-cli control: %1 (the run is kept, marked incomplete)")
                       .arg(QString::fromStdString(recorded.reason)));
        return 1;
    }
    return 0;
}

} // namespace

int runControlCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    addControlOptions(parser);
    parseOrThrow(parser, arguments, 1, 1);
    const bool onPort = parser.isSet(QStringLiteral("port"));
    if (onPort == parser.isSet(QStringLiteral("virtual")))
        throw CliError("give one of --virtual soft2d|soft3d and --port PATH");
    for (const char* name : {"reference", "session", "run"})
        if (!parser.isSet(QString::fromLatin1(name)))
            throw CliError(std::string("missing --") + name);
    const std::string rigName = parser.value(QStringLiteral("virtual")).toStdString();
    const std::string run = parser.value(QStringLiteral("run")).toStdString();
    try {
        koopman::checkRecordingRunName(run);
    } catch (const std::exception& e) {
        throw CliError(std::string("--run: ") + e.what());
    }
    koopman::ControlWeights weights;
    weights.horizon = intOption(parser, QStringLiteral("horizon"), 10, 1, 1000);
    weights.q = doubleOption(parser, QStringLiteral("q"), 1.0, 0.0, 1e12);
    weights.r = doubleOption(parser, QStringLiteral("r"), 0.01, 0.0, 1e12);
    weights.s = doubleOption(parser, QStringLiteral("s"), 1.0, 0.0, 1e12);
    if (weights.q + weights.r + weights.s <= 0.0)
        throw CliError("--q, --r and --s are all 0: the plan would be undetermined");
    weights.outputMin = numberListOption(parser, QStringLiteral("y-min"), true);
    weights.outputMax = numberListOption(parser, QStringLiteral("y-max"), true);
    koopman::ControlRunPlan plan;
    plan.session = parser.value(QStringLiteral("session")).toStdString();
    plan.run = run;
    plan.settle = doubleOption(parser, QStringLiteral("settle"), 10.0, 0.0, 1e9);
    plan.seed =
        static_cast<std::uint64_t>(intOption(parser, QStringLiteral("seed"), 0, 0, INT_MAX));
    try {
        if (parser.isSet(QStringLiteral("qp")))
            weights.algorithm =
                koopman::qpAlgorithmFromString(parser.value(QStringLiteral("qp")).toStdString());
    } catch (const koopman::InputError& e) {
        throw CliError(std::string("--qp: ") + e.what());
    }

    const auto registry = makeRegistry(parser);
    const QString modelPath = parser.positionalArguments().at(1);
    const koopman::SavedModel saved = loadModelArgument(modelPath, *registry);
    const std::string modelFile = koopman::printable(modelPath.toStdString());
    const std::string referenceFile = parser.value(QStringLiteral("reference")).toStdString();
    if (onPort) {
        // The rig's channels and Ts are known only after its handshake: the model's Ts reads
        // the reference, and the recorder refuses a rig that differs before it sends START.
        if (!(saved.samplePeriod > 0.0))
            throw CliError(modelFile + ": the model has no sample_period; --port needs it");
        try {
            (void)koopman::liftedPredictorOf(saved);
        } catch (const std::exception& e) {
            throw CliError(modelFile + ": " + e.what());
        }
        kw::serial::MpcRunSpec spec;
        try {
            spec.reference =
                koopman::readReferenceCsv(referenceFile, saved.outputs, saved.samplePeriod);
        } catch (const koopman::InputError& e) {
            throw CliError(e.what());
        }
        double duration = static_cast<double>(spec.reference.samples()) * saved.samplePeriod;
        if (parser.isSet(QStringLiteral("duration")))
            duration = doubleOption(parser, QStringLiteral("duration"), 0.0, 1e-9, 1e7);
        const QString port = parser.value(QStringLiteral("port"));
        spec.model = saved;
        spec.weights = weights;
        spec.settle = plan.settle;
        spec.details = {{"model", modelPath.toStdString()},
                        {"reference", referenceFile},
                        {"rig", "serial port " + port.toStdString() + ", real time"},
                        {"budget", kw::serial::kRealTimeBudgetFraction * saved.samplePeriod}};
        const int baud = intOption(parser, QStringLiteral("baud"), 115200, 50, 4'000'000);
        return runOnPort(port, baud, std::move(spec), plan, duration,
                         parser.isSet(QStringLiteral("json")));
    }
    std::unique_ptr<koopman::Rig> rig;
    koopman::Reference reference;
    std::unique_ptr<koopman::KoopmanMpc> mpc;
    try {
        rig = koopman::makeVirtualRig(rigName, plan.seed);
    } catch (const koopman::InputError& e) {
        throw CliError(std::string("--virtual: ") + e.what());
    }
    try {
        mpc = std::make_unique<koopman::KoopmanMpc>(koopman::liftedPredictorOf(saved),
                                                    koopman::mpcSettingsFor(saved, *rig, weights));
    } catch (const std::exception& e) {
        throw CliError(modelFile + ": " + e.what());
    }
    try {
        reference = koopman::readReferenceCsv(referenceFile, saved.outputs, rig->samplePeriod());
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }
    if (parser.isSet(QStringLiteral("duration"))) {
        const double duration = doubleOption(parser, QStringLiteral("duration"), 0.0, 1e-9, 1e7);
        plan.samples =
            static_cast<koopman::Index>(std::max(1.0, std::round(duration / rig->samplePeriod())));
    }
    plan.details = {{"model", modelPath.toStdString()},
                    {"reference", referenceFile},
                    {"rig", "virtual " + rigName + ", lock-step"}};

    koopman::ControlOutcome outcome;
    try {
        outcome = koopman::runClosedLoop(*rig, saved, *mpc, reference, plan);
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }
    printOutcome(outcome, plan.settle, parser.isSet(QStringLiteral("json")));
    return 0;
}

} // namespace kwcli
