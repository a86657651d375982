// koopman-cli rig: serves a virtual rig (soft2d, soft3d) on a new pseudo-terminal, speaking
// shared/PROTOCOL.md, so that the recorder, the GUI's serial panel or any other host can be
// tried without hardware. The device path is the first line of stdout.
#include "cli/CliSupport.h"
#include "cli/Commands.h"

#include "koopman/Error.h"
#include "serial/RigPorts.h"
#include "serial/TerminationSignals.h"
#include "serial/VirtualRigServer.h"

#include <QCoreApplication>

#include <climits>
#include <cstdio>
#include <limits>

namespace kwcli {

int runRigCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Serve a virtual rig on a new pseudo-terminal (PROTOCOL.md v1) and print its device "
        "path on the first line of stdout. Runs until Ctrl-C / SIGTERM, or until "
        "--disconnect-after closes the line."));
    const ValueOptions add{parser};
    add("virtual", "The virtual rig: soft2d or soft3d.", "RIG");
    parser.addOption({QStringLiteral("pty"),
                      QStringLiteral("Serve on a new pseudo-terminal (the only transport).")});
    add("speed", "Sample periods per real sample period (default 1: real time; 20: 20x).", "X");
    add("seed", "Seed of the rig's sensor noise (default 0).", "S");
    add("corrupt-every", "Send every N-th S line with a wrong CRC (fault injection).", "N");
    add("drop-every", "Withhold every N-th S line (fault injection).", "N");
    add("disconnect-after", "Close the line after N S lines, as a pulled cable.", "N");
    add("watchdog", "Seconds of host silence before the watchdog stops sampling (default 1).",
        "SEC");
    add("log", "Write every line sent and received to FILE (tx/rx/tx-corrupt/tx-drop).", "FILE");
    parseOrThrow(parser, arguments, 0, 0);
    if (!parser.isSet(QStringLiteral("virtual")))
        throw CliError("missing --virtual soft2d|soft3d");
    if (!parser.isSet(QStringLiteral("pty")))
        throw CliError("missing --pty (a virtual rig is served on a pseudo-terminal)");

    kw::serial::VirtualRigOptions options;
    options.rig = parser.value(QStringLiteral("virtual")).toStdString();
    options.speed = doubleOption(parser, QStringLiteral("speed"), 1.0, 1e-3, 1e4);
    options.seed =
        static_cast<std::uint64_t>(intOption(parser, QStringLiteral("seed"), 0, 0, INT_MAX));
    options.corruptEvery = intOption(parser, QStringLiteral("corrupt-every"), 0, 0, INT_MAX);
    options.dropEvery = intOption(parser, QStringLiteral("drop-every"), 0, 0, INT_MAX);
    options.disconnectAfter = intOption(parser, QStringLiteral("disconnect-after"), 0, 0, INT_MAX);
    options.watchdogSeconds = doubleOption(parser, QStringLiteral("watchdog"), 1.0, 0.01, 3600.0);
    options.logPath = parser.value(QStringLiteral("log"));

    std::unique_ptr<kw::serial::VirtualRigServer> server;
    try {
        server = std::make_unique<kw::serial::VirtualRigServer>(options);
    } catch (const std::exception& e) {
        throw CliError(e.what());
    }
    kw::serial::TerminationSignals termination;
    QObject::connect(&termination, &kw::serial::TerminationSignals::requested, server.get(),
                     [] { QCoreApplication::exit(0); });
    QObject::connect(server.get(), &kw::serial::VirtualRigServer::disconnected, server.get(),
                     [] { QCoreApplication::exit(0); });
    const auto id = server->endpoint().identity();
    // The GUI's Serial panel lists the announced pty (the system's port list has no ptys).
    const kw::serial::RigAnnouncement announcement(server->devicePath(),
                                                   QString::fromStdString(id.name));
    std::printf("%s\n", server->devicePath().toLocal8Bit().constData());
    std::fflush(stdout);
    std::fprintf(stderr, "koopman-cli rig: serving %s (ts %g s, speed %gx) on %s\n",
                 id.name.c_str(), id.samplePeriod, options.speed,
                 server->devicePath().toLocal8Bit().constData());
    server->start();
    const int code = QCoreApplication::exec();
    std::fprintf(stderr, "koopman-cli rig: sent %u samples\n", server->samplesSent());
    return code;
}

} // namespace kwcli
