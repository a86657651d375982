// koopman-cli: the workbench without a window (CONTRACT.md "Command line").
#include "cli/CliSupport.h"
#include "cli/Commands.h"
#include "koopman/BuildInfo.h"
#include "registry/PluginRegistry.h"
#include "koopman/data/SafeInput.h"

#include <QApplication>
#include <QCoreApplication>

#include <cerrno>
#include <cstdio>
#include <sys/stat.h>
#include <unistd.h>
#include <exception>
#include <memory>

namespace {

struct Command {
    const char* name;
    const char* summary;
    bool needsWidgets; ///< renders figures with QCustomPlot: needs a QApplication (offscreen)
    int (*run)(const QStringList&);
};

// The command table: one line per command.
const Command kCommands[] = {
    {"plugins", "list the basis and model plugins found, and the ones skipped", false,
     kwcli::runPluginsCommand},
    {"session", "open a session and print its runs and channels", false,
     kwcli::runSessionCommand},
    {"excite", "print the excitation of METHOD.md section 9 as CSV", false, kwcli::runExciteCommand},
    {"simulate", "record a session from the virtual soft2d or soft3d rig", false, kwcli::runSimulateCommand},
    {"sweep", "Algorithm 1: every basis x model x degree, best degree, report", true, kwcli::runSweepCommand},
    {"merge", "merge the PART.json of every shard of a sweep: results and report", true,
     kwcli::runMergeCommand},
    {"fit", "fit one model and score it on the training and test parts", false, kwcli::runFitCommand},
    {"predict", "free-run a saved model (MODEL.json) on a session's runs", false, kwcli::runPredictCommand},
    {"analyze", "modes, frequency response, horizon curve and residuals of a saved model", false,
     kwcli::runAnalyzeCommand},
    {"export", "write a saved model for MATLAB (.mat) or NumPy (.npz)", false,
     kwcli::runExportCommand},
    {"rig", "serve a virtual rig (soft2d, soft3d) on a pseudo-terminal", false, kwcli::runRigCommand},
    {"record", "record a run from a rig on a serial port into a session", false, kwcli::runRecordCommand},
    {"control", "closed-loop Koopman MPC of a virtual rig with a saved KLM, recorded", false,
     kwcli::runControlCommand},
    {"reference", "write a reference trajectory for control inside a model's training range",
     false, kwcli::runReferenceCommand},
};

void printUsage(FILE* to) {
    std::fprintf(to, "Usage: koopman-cli <command> [options]   (koopman-cli <command> --help)\n\n"
                     "Commands:\n");
    for (const Command& c : kCommands)
        std::fprintf(to, "  %-10s %s\n", c.name, c.summary);
}

} // namespace

int main(int argc, char** argv) {
    kw::quietPluginLoaderLogging();
    if (argc < 2) {
        printUsage(stderr);
        return 2;
    }
    const QByteArray name = argv[1];
    if (name == "--help" || name == "-h" || name == "help") {
        printUsage(stdout);
        return 0;
    }
    if (name == "--version") {
        std::printf("koopman-cli %s (%s)\n", KW_VERSION, KW_GIT_COMMIT);
        return 0;
    }
    const Command* command = nullptr;
    for (const Command& c : kCommands)
        if (name == c.name)
            command = &c;
    if (!command) {
        std::fprintf(stderr, "koopman-cli: unknown command '%s' (see koopman-cli --help)\n",
                     koopman::printable(name.toStdString(), koopman::kMaxQuotedChars).c_str());
        return 2;
    }
    // Figures need widgets, and a display is never required: force the offscreen platform
    // unless the user chose one.
    std::unique_ptr<QCoreApplication> app;
    if (command->needsWidgets) {
        if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
            qputenv("QT_QPA_PLATFORM", "offscreen");
        // Without XDG_RUNTIME_DIR (CI, ssh, cron) Qt warns on stderr, which would break the
        // one-line error rule: give it a private folder of its own.
        if (qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) {
            const QByteArray dir = QByteArray("/tmp/koopman-runtime-") + QByteArray::number(getuid());
            if (mkdir(dir.constData(), 0700) == 0 || errno == EEXIST)
                qputenv("XDG_RUNTIME_DIR", dir);
        }
        app = std::make_unique<QApplication>(argc, argv);
    } else {
        app = std::make_unique<QCoreApplication>(argc, argv);
    }
    QCoreApplication::setApplicationName(QStringLiteral("koopman-cli"));
    QCoreApplication::setApplicationVersion(QStringLiteral(KW_VERSION));
    try {
        return command->run(QCoreApplication::arguments());
    } catch (const kwcli::CliError& e) {
        // One line, whatever names the message quotes (koopman::printable).
        std::fprintf(stderr, "koopman-cli %s: %s\n", command->name,
                     koopman::printable(e.what()).c_str());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "koopman-cli %s: %s\n", command->name,
                     koopman::printable(e.what()).c_str());
        return 1;
    }
}
