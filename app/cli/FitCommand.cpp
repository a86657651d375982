// koopman-cli fit: one model fitted and scored on the training and test parts (CONTRACT.md).
#include "cli/CliSupport.h"
#include "cli/Commands.h"
#include "cli/ParameterOptions.h"
#include "cli/ProgressLine.h"
#include "cli/ScoreTable.h"
#include "registry/HostMachineRate.h"

#include "koopman/BuildInfo.h"
#include "koopman/Error.h"
#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/models/FitProgress.h"

#include <QCommandLineParser>

#include <cstdio>

namespace kwcli {

namespace {

void addFitOptions(QCommandLineParser& parser, const ParameterOptions& parameters) {
    parser.setApplicationDescription(QStringLiteral(
        "Fits one model on the training parts of SESSION and scores its free run on the training "
        "and test parts (NRMSE, METHOD.md §7). The model and basis parameters are those of the "
        "loaded plugins' metadata (docs/parameters.md)."));
    parser.addPositionalArgument(QStringLiteral("fit"), QStringLiteral("The command."));
    parser.addPositionalArgument(QStringLiteral("SESSION"),
                                 QStringLiteral("Session folder, session.json, .csv or .mat."));
    const auto value = [&](const char* name, const char* help, const char* valueName) {
        parser.addOption(
            {QString::fromLatin1(name), QString::fromUtf8(help), QString::fromLatin1(valueName)});
    };
    value("model", "Model plugin id: linear, bilinear, nonlinear, ssm, …", "M");
    value("basis", "Basis plugin id: monomial, hermite, gaussian, fourier, sparse-fourier, … "
                   "(required except for ssm).", "B");
    parameters.addTo(parser);
    value("horizon", "Also score h-step-ahead predictions for this h >= 1.", "H");
    value("max-memory", "Refuse a fit needing more than this (bytes, or with K/M/G/T; "
                        "default 70% of the available memory).", "BYTES");
    value("max-seconds", "Refuse a fit whose estimated work takes longer than this at this "
                         "machine's measured rate (default: no limit).", "S");
    value("save", "Write the fitted model to this MODEL.json.", "MODEL.json");
    parser.addOption({QStringLiteral("quiet"),
                      QStringLiteral("No progress line on stderr (there is one only on a "
                                     "terminal, for fits longer than a second).")});
    addJsonOption(parser);
    addCsvColumnOptions(parser);
    addPluginDirOption(parser);
}

std::string requiredValue(const QCommandLineParser& parser, const QString& name,
                          const std::string& why) {
    if (!parser.isSet(name) || parser.value(name).trimmed().isEmpty())
        throw CliError("--" + name.toStdString() + " is required" + why);
    return parser.value(name).trimmed().toStdString();
}

koopman::FitRequest requestFrom(const QCommandLineParser& parser,
                                const ParameterOptions& parameters,
                                const kw::PluginRegistry& registry) {
    koopman::FitRequest r;
    r.config.model = requiredValue(parser, QStringLiteral("model"), "");
    const kw::PluginEntry* model = registry.entry("model", r.config.model);
    if (!model)
        throw CliError("--model: unknown model '" + r.config.model + "' (known: " +
                       registry.knownIds("model") + ")");
    const kw::PluginEntry* basis = nullptr;
    if (!model->model->needsBasis()) {
        if (parser.isSet(QStringLiteral("basis")))
            printError(QStringLiteral("warning: --basis is ignored by model '%1' (no basis)")
                           .arg(QString::fromStdString(r.config.model)));
    } else {
        r.config.basis =
            requiredValue(parser, QStringLiteral("basis"), " for model '" + r.config.model + "'");
        basis = registry.entry("basis", r.config.basis);
        if (!basis)
            throw CliError("--basis: unknown basis '" + r.config.basis +
                           "' (known: " + registry.knownIds("basis") + ")");
    }
    parameters.applyToFit(parser, *model, basis, r.config);
    r.horizon = intOption(parser, QStringLiteral("horizon"), 0, 1, 1000000);
    r.maxMemoryBytes = bytesOption(parser, QStringLiteral("max-memory"), 0.0);
    r.maxSeconds = doubleOption(parser, QStringLiteral("max-seconds"),
                                koopman::FitRequest{}.maxSeconds, 0.0, 1e12);
    r.rate = kw::hostMachineRate();
    return r;
}

void printHuman(const koopman::FitOutcome& o) {
    const nlohmann::json j = o.toJson();
    const auto dim = [&](const char* key) {
        return j[key].is_null() ? std::string("-") : j[key].dump();
    };
    std::printf("%s / %s", o.config.model.c_str(),
                o.config.basis.empty() ? "(no basis)" : o.config.basis.c_str());
    if (!o.config.basis.empty())
        std::printf(", degree %d", o.config.degree());
    std::printf(", %d delay(s), rollout %s, ridge %g\n", o.config.delays,
                koopman::toString(o.config.rollout), o.config.ridge);
    std::printf("basis_dim %s, lifted_dim %s, regressor_dim %s", dim("basis_dim").c_str(),
                dim("lifted_dim").c_str(), dim("regressor_dim").c_str());
    if (o.dims.order)
        std::printf(", order %d", *o.dims.order);
    if (o.route == koopman::FitRoute::Kernel)
        std::printf("; kernel route (docs/kernel-route.md)");
    std::printf("; fit %.3f s; status %s\n\n", o.fitSeconds, koopman::toString(o.status));
    printScoreTable({{"train", &o.train}, {"test", &o.test}});
    if (o.trainAhead && o.testAhead) {
        std::printf("\n%d-step-ahead:\n", o.trainAhead->horizon);
        printScoreTable({{"train", &*o.trainAhead}, {"test", &*o.testAhead}});
    }
    if (o.health && !o.health->warnings.empty()) { // docs/health.md
        std::printf("\nhealth:\n");
        for (const std::string& w : o.health->warnings)
            std::printf("  %s\n", w.c_str());
    }
}

} // namespace

int runFitCommand(const QStringList& arguments) {
    // The options depend on the plugins, so the registry is loaded before parsing (with the
    // --plugin-dir folders found by a first, lenient pass).
    const auto registry = makeRegistry(pluginDirsOf(arguments));
    const ParameterOptions parameters(*registry);
    QCommandLineParser parser;
    addFitOptions(parser, parameters);
    parseOrThrow(parser, arguments, 1, 1);
    const koopman::PluginLookup lookup = registry->lookup();
    const koopman::FitRequest request = requestFrom(parser, parameters, *registry);
    const QString sessionPath = parser.positionalArguments().at(1);
    const koopman::Session session = loadSessionArgument(sessionPath, parser);

    koopman::FitOutcome outcome;
    try {
        ProgressLine line(!parser.isSet(QStringLiteral("quiet")) &&
                              ProgressLine::stderrIsTerminal());
        const koopman::ScopedFitProgress progress(
            [&line](const std::string& stage, double done, double total) {
                line.update(stage, total > 0.0 ? done / total : 0.0);
            });
        outcome = koopman::runFit(session, request, lookup);
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }
    for (const std::string& w : outcome.warnings)
        printError(QStringLiteral("warning: ") + QString::fromStdString(w));

    if (parser.isSet(QStringLiteral("json")))
        printJson(outcome.toJson());
    else
        printHuman(outcome);

    if (outcome.status == koopman::FitStatus::Refused ||
        outcome.status == koopman::FitStatus::Failed) {
        printError(QStringLiteral("koopman-cli fit: %1: %2")
                       .arg(QString::fromLatin1(koopman::toString(outcome.status)),
                            QString::fromStdString(outcome.reason)));
        return 1;
    }
    if (parser.isSet(QStringLiteral("save"))) {
        const std::string file = parser.value(QStringLiteral("save")).toStdString();
        try {
            koopman::writeFileAtomically(
                file, koopman::savedModelJson(outcome, session, KW_VERSION).dump(2) + "\n");
        } catch (const std::exception& e) {
            throw CliError("--save: " + file + ": " + e.what());
        }
    }
    return 0;
}

} // namespace kwcli
