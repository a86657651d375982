// koopman-cli record: drives a rig over the serial protocol (shared/PROTOCOL.md) with the
// excitation of METHOD.md §9 and records a new run into a session, headless. The recording
// runs on its own thread; Ctrl-C / SIGTERM / SIGHUP leave the rig safe and the run on record.
#include "cli/CliSupport.h"
#include "cli/Commands.h"
#include "cli/PortRecording.h"

#include "serial/Recorder.h"

#include <QCoreApplication>

#include <climits>
#include <csignal>
#include <cstdio>
#include <limits>

namespace kwcli {

namespace {

nlohmann::json outcomeJson(const kw::serial::RecordingOutcome& o, const std::string& session,
                           const std::string& run) {
    return {{"session", session},
            {"run", run},
            {"file", o.runFile.generic_string()},
            {"complete", o.complete},
            {"run_created", o.runCreated},
            {"reason", o.reason},
            {"rig", o.rigLine},
            {"planned", o.plannedSamples},
            {"received", o.counts.received},
            {"on_disk", o.onDisk},
            {"dropped", o.counts.dropped},
            {"duplicates", o.counts.duplicates},
            {"malformed", o.counts.malformed},
            {"gaps", o.gaps},
            {"stalls", o.stalls},
            {"clamped", o.clampWarnings}};
}

} // namespace

int runRecordCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Record a run from a rig on a serial port (PROTOCOL.md v1) into a session, driving it "
        "with the excitation of METHOD.md section 9. The session is created from the rig's "
        "identity when DIR has no session.json. Exit 0: complete run; 1: run kept but "
        "incomplete (interrupted, disconnected); 2: bad input or no rig."));
    const ValueOptions add{parser};
    add("port", "Serial port: a name (ttyACM0) or a path (/dev/ttyACM0, /dev/pts/3).", "PATH");
    add("baud", "Baud rate (default 115200).", "B");
    add("session", "Session folder to record into.", "DIR");
    add("run", "Name of the new run (its file: runs/NAME.csv).", "NAME");
    add("duration", "Length of the run in seconds of rig time.", "SEC");
    add("transition", "Transition time T of the excitation, seconds.", "T");
    add("lo", "Lowest excitation level (default: each input channel's MIN).", "A");
    add("hi", "Highest excitation level (default: each input channel's MAX).", "B");
    add("seed", "Seed of the excitation's levels (default 0).", "S");
    add("role", "Role of the run: train (default) or test.", "ROLE");
    addJsonOption(parser);
    parseOrThrow(parser, arguments, 0, 0);
    for (const char* name : {"port", "session", "run", "duration", "transition"})
        if (!parser.isSet(QString::fromLatin1(name)))
            throw CliError(std::string("missing --") + name);

    const double big = std::numeric_limits<double>::max();
    kw::serial::RecordingPlan plan;
    const QString port = parser.value(QStringLiteral("port"));
    const int baud = intOption(parser, QStringLiteral("baud"), 115200, 50, 4'000'000);
    plan.session = parser.value(QStringLiteral("session")).toStdString();
    plan.run = parser.value(QStringLiteral("run")).toStdString();
    plan.duration = doubleOption(parser, QStringLiteral("duration"), 0.0, 1e-9, 1e9);
    plan.transition = doubleOption(parser, QStringLiteral("transition"), 0.0, 1e-9, 1e9);
    if (parser.isSet(QStringLiteral("lo")))
        plan.lo = doubleOption(parser, QStringLiteral("lo"), 0.0, -big, big);
    if (parser.isSet(QStringLiteral("hi")))
        plan.hi = doubleOption(parser, QStringLiteral("hi"), 0.0, -big, big);
    if (plan.lo && plan.hi && *plan.lo > *plan.hi)
        throw CliError("--lo is above --hi");
    plan.seed =
        static_cast<std::uint64_t>(intOption(parser, QStringLiteral("seed"), 0, 0, INT_MAX));
    const QString role = parser.value(QStringLiteral("role"));
    if (role.isEmpty() || role == QLatin1String("train"))
        plan.role = koopman::RunRole::Train;
    else if (role == QLatin1String("test"))
        plan.role = koopman::RunRole::Test;
    else
        throw CliError("--role must be train or test, not '" + role.toStdString() + "'");
    const bool json = parser.isSet(QStringLiteral("json"));
    // Checked before the rig is woken: a bad name is refused with nothing connected or made.
    try {
        koopman::checkRecordingRunName(plan.run);
    } catch (const std::exception& e) {
        throw CliError(std::string("--run: ") + e.what());
    }

    const kw::serial::RecordingOutcome outcome =
        recordOnPort(plan, port, baud, QStringLiteral("record"));

    if (!outcome.runCreated)
        throw CliError(outcome.reason);
    if (json) {
        printJson(outcomeJson(outcome, plan.session.generic_string(), plan.run));
    } else {
        std::printf("%s: %zu of %zu samples, %zu on disk (dropped %zu, duplicates %zu, malformed "
                    "%zu, gaps %zu) -> %s\n",
                    outcome.complete ? "complete" : "INCOMPLETE", outcome.counts.received,
                    outcome.plannedSamples, outcome.onDisk, outcome.counts.dropped,
                    outcome.counts.duplicates,
                    outcome.counts.malformed, outcome.gaps.size(),
                    outcome.runFile.generic_string().c_str());
    }
    if (!outcome.complete) {
        printError(QStringLiteral("koopman-cli record: %1 (the run is kept, marked incomplete)")
                       .arg(QString::fromStdString(outcome.reason)));
        return 1;
    }
    return 0;
}

} // namespace kwcli
