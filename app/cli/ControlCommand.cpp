// koopman-cli control: closed-loop Koopman MPC (METHOD.md §10, docs/control.md) on a built-in
// virtual rig in lock-step, the run recorded into a session. The loop itself is core's
// (koopman::runClosedLoop); this file only reads the options and prints the outcome.
#include "cli/CliSupport.h"
#include "cli/Commands.h"

#include "koopman/Error.h"
#include "koopman/control/ClosedLoop.h"
#include "koopman/data/RecordingStore.h"
#include "koopman/data/SafeInput.h"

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
            "in lock-step (as fast as it computes). Each sample relifts from the measured\n"
            "outputs, plans N_p inputs within the rig's input range by a box-constrained QP\n"
            "(ALGLIB minqp) and applies the first. The run is\n"
            "recorded into a session (inputs applied, outputs measured, aux = pressures and the\n"
            "reference as ref_<output>); a new DIR becomes a control session of that rig.\n"
            "Weights are in the model's scaled units: Q = q I, R = r I, S = s I."));
    const auto add = [&p](const char* name, const char* help, const char* value) {
        p.addOption(
            {QString::fromLatin1(name), QString::fromLatin1(help), QString::fromLatin1(value)});
    };
    add("virtual", "The virtual rig to control: soft2d or soft3d.", "RIG");
    add("port", "A rig on a serial port (not yet: refused).", "PATH");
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
    add("qp", "minqp algorithm: quickqp (default), bleic, dense-aul, dense-ipm.", "ALGO");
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

} // namespace

int runControlCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    addControlOptions(parser);
    parseOrThrow(parser, arguments, 1, 1);
    if (parser.isSet(QStringLiteral("port")))
        throw CliError("--port: control of a rig on a serial port is not yet implemented; use "
                       "--virtual soft2d|soft3d");
    for (const char* name : {"virtual", "reference", "session", "run"})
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
    const std::string referenceFile = parser.value(QStringLiteral("reference")).toStdString();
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
    if (parser.isSet(QStringLiteral("json"))) {
        printJson(outcomeJson(outcome));
    } else {
        std::printf("tracking NRMSE %s over %lld samples from t >= %g s; solve ms median %.3f "
                    "p99 %.3f max %.3f; %lld late of %lld -> %s\n",
                    outcome.trackingNrmse ? std::to_string(*outcome.trackingNrmse).c_str() : "null",
                    static_cast<long long>(outcome.scored), plan.settle, outcome.medianMs,
                    outcome.p99Ms, outcome.maxMs, static_cast<long long>(outcome.lateSolves),
                    static_cast<long long>(outcome.solves),
                    outcome.runFile.generic_string().c_str());
    }
    return 0;
}

} // namespace kwcli
