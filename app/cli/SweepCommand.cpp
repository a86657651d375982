// koopman-cli sweep: Algorithm 1 over every combination (CONTRACT.md), with an optional report.
#include "cli/CliSupport.h"
#include "cli/Commands.h"
#include "cli/ParameterOptions.h"
#include "cli/ProgressLine.h"
#include "report/ReportWriter.h"
#include "report/SweepTables.h"
#include "registry/HostMachineRate.h"

#include "koopman/Error.h"
#include "koopman/evaluation/Sweep.h"
#include "koopman/models/ModelConfig.h"

#include <QCommandLineParser>
#include <QDir>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace kwcli {

namespace {

void addSweepOptions(QCommandLineParser& p, const ParameterOptions& parameters) {
    p.setApplicationDescription(QStringLiteral(
        "Fits every basis x model x degree (x delay count) of SESSION, marks the best degree\n"
        "of each (basis, model, delays) by the free-run NRMSE on a validation hold-out, and\n"
        "refits every cell on all training data (METHOD.md section 8)."));
    p.addPositionalArgument(QStringLiteral("sweep"), QStringLiteral("The command."));
    p.addPositionalArgument(QStringLiteral("SESSION"),
                            QStringLiteral("Session folder, session.json, .csv or .mat."));
    const auto opt = [&p](const char* name, const char* help, const char* value = nullptr) {
        if (value)
            p.addOption({QString::fromLatin1(name), QString::fromUtf8(help),
                         QString::fromLatin1(value)});
        else
            p.addOption({QString::fromLatin1(name), QString::fromUtf8(help)});
    };
    opt("bases", "Basis plugin ids, comma-separated (monomial,hermite,...).", "B,...");
    opt("models", "Model plugin ids, comma-separated (linear,bilinear,nonlinear[,ssm]).", "M,...");
    opt("degrees", "Degrees rho to sweep: P or P1-P2, within every swept basis's bounds.", "P1-P2");
    opt("ridges", "Ridge values lambda to sweep as one more grid dimension, e.g. 0,1e-6,1e-3 "
                  "(the hold-out picks the best degree and lambda; instead of --ridge).", "L1,L2,...");
    opt("delays", "Delay counts d: D or D1-D2 (default 1), within every swept model's bounds.",
        "D1-D2");
    opt("baseline", "Add one baseline model per delay count (ssm).", "MODEL");
    opt("validation", "Held-out fraction F of every training part, 0 < F < 1 (default 0.2).",
        "F");
    opt("report", "Write tables, CSV/JSON and figures into DIR.", "DIR");
    opt("jobs", "Cells fitted in parallel (default: all cores).", "N");
    opt("max-memory", "Memory budget shared by all parallel fits (bytes, K/M/G suffix).",
        "BYTES");
    opt("max-seconds", "Refuse a cell whose estimated work takes longer than this at its "
                       "share of this machine's measured rate (default 600; 0: no limit).", "S");
    opt("horizon", "Also score the h-step-ahead NRMSE.", "H");
    // Every other model and basis parameter, shared by all cells, from the plugins' schemas.
    parameters.addTo(p);
    opt("quiet", "No progress line on stderr (there is one only on a terminal).");
    addJsonOption(p);
    addPluginDirOption(p);
    addCsvColumnOptions(p);
}

/// Every id must name a loaded plugin of the kind; the message lists the known ones.
void checkIds(const QStringList& ids, const kw::PluginRegistry& registry, const char* kind,
              const char* option) {
    for (const QString& id : ids) {
        const std::string s = id.toStdString();
        const bool known = std::string(kind) == "basis" ? registry.basis(s) != nullptr
                                                        : registry.model(s) != nullptr;
        if (!known)
            throw CliError(std::string("--") + option + ": unknown " + kind + " '" + s +
                           "' (known: " + registry.knownIds(kind) + ")");
    }
}

std::vector<std::string> toStd(const QStringList& list) {
    std::vector<std::string> out;
    for (const QString& s : list)
        out.push_back(s.toStdString());
    return out;
}

/// "0,1e-6,1e-3" as λ values: finite, >= 0, no repeats (a repeated λ would be the same cell).
std::vector<double> ridgeList(const QString& text) {
    std::vector<double> values;
    for (const QString& item : text.split(QLatin1Char(','))) {
        bool ok = false;
        const double lambda = item.trimmed().toDouble(&ok);
        if (!ok || !std::isfinite(lambda) || lambda < 0.0)
            throw CliError("--ridges: expected a comma-separated list of numbers >= 0 (λ), got '" +
                           item.trimmed().toStdString() + "' in '" + text.toStdString() + "'");
        if (std::find(values.begin(), values.end(), lambda) != values.end())
            throw CliError("--ridges: λ = " + item.trimmed().toStdString() + " is listed twice");
        values.push_back(lambda);
    }
    return values;
}

koopman::SweepRequest requestFrom(const QCommandLineParser& p, const ParameterOptions& parameters,
                                  const kw::PluginRegistry& reg) {
    for (const char* required : {"models", "degrees"})
        if (!p.isSet(QString::fromLatin1(required)))
            throw CliError(std::string("--") + required + " is required (see --help)");
    koopman::SweepRequest r;
    const QStringList models = listOption(p, QStringLiteral("models"));
    checkIds(models, reg, "model", "models");
    r.models = toStd(models);
    bool needsBasis = false;
    for (const auto& m : r.models)
        needsBasis = needsBasis || reg.model(m)->needsBasis();
    if (needsBasis && !p.isSet(QStringLiteral("bases")))
        throw CliError("--bases is required for models with a basis (see --help)");
    const QStringList bases = p.isSet(QStringLiteral("bases"))
                                  ? listOption(p, QStringLiteral("bases")) : QStringList();
    checkIds(bases, reg, "basis", "bases");
    r.bases = toStd(bases);
    std::tie(r.degreeFrom, r.degreeTo) = rangeOption(p, QStringLiteral("degrees"), {1, 1});
    std::tie(r.delaysFrom, r.delaysTo) = rangeOption(p, QStringLiteral("delays"), {1, 1});
    if (p.isSet(QStringLiteral("ridges")))
        r.ridges = ridgeList(p.value(QStringLiteral("ridges")));
    if (p.isSet(QStringLiteral("ridges")) && p.isSet(QStringLiteral("ridge")))
        throw CliError("--ridge and --ridges: give one λ or a list of them, not both");
    if (p.isSet(QStringLiteral("baseline"))) {
        const QString id = p.value(QStringLiteral("baseline"));
        checkIds({id}, reg, "model", "baseline");
        if (reg.model(id.toStdString())->needsBasis())
            throw CliError("--baseline: '" + id.toStdString() +
                           "' needs a basis; a baseline is a model without one (ssm)");
        r.ssmBaseline = true;
        r.baselineModel = id.toStdString();
    }
    r.validationFraction = doubleOption(p, QStringLiteral("validation"), 0.2, 0.0, 1.0);
    if (!(r.validationFraction > 0.0 && r.validationFraction < 1.0))
        throw CliError("--validation: expected a fraction strictly between 0 and 1, got '" +
                       p.value(QStringLiteral("validation")).toStdString() + "'");
    r.jobs = intOption(p, QStringLiteral("jobs"), 0, 1, 1024);
    r.maxMemoryBytes = bytesOption(p, QStringLiteral("max-memory"), 0.0);
    r.maxSeconds = doubleOption(p, QStringLiteral("max-seconds"),
                                koopman::SweepRequest{}.maxSeconds, 0.0, 1e12);
    r.rate = kw::hostMachineRate();
    r.horizon = intOption(p, QStringLiteral("horizon"), 0, 1, 100000);

    // The plugins the cells use, for the bounds of the ranges and the shared parameters.
    std::vector<const kw::PluginEntry*> modelEntries, basisEntries;
    for (const std::string& id : r.models)
        modelEntries.push_back(reg.entry("model", id));
    if (r.ssmBaseline)
        modelEntries.push_back(reg.entry("model", r.baselineModel));
    if (needsBasis)
        for (const std::string& id : r.bases)
            basisEntries.push_back(reg.entry("basis", id));
    for (const kw::PluginEntry* basis : basisEntries)
        for (const int degree : {r.degreeFrom, r.degreeTo})
            checkAgainstSchema(*basis, "degree", degree, "degrees");
    for (const kw::PluginEntry* model : modelEntries)
        for (const int delays : {r.delaysFrom, r.delaysTo})
            checkAgainstSchema(*model, "delays", delays, "delays");
    parameters.applyToSweep(p, modelEntries, basisEntries, r.common);
    return r;
}

std::string scoreText(const koopman::PartSetScore& score, koopman::FitStatus status) {
    return kw::nrmseText(score, status);
}

void printTable(const koopman::SweepResult& result) {
    std::printf("%-16s %-10s %6s %3s %8s %8s %10s %10s %10s %4s %s\n", "basis", "model", "degree",
                "d", "N_h", "N", "validation", "train", "test", "best", "status");
    for (const auto& c : result.cells) {
        const auto& o = c.outcome;
        const std::string valid = o.validation
                                      ? scoreText(*o.validation, o.status)
                                      : std::string(koopman::toString(o.status));
        const auto dim = [](const std::optional<std::uint64_t>& v) {
            return v ? std::to_string(*v) : std::string("-");
        };
        std::string status = koopman::toString(o.status);
        if (o.route == koopman::FitRoute::Kernel)
            status += " (kernel route)";
        if (!o.reason.empty())
            status += ": " + o.reason;
        std::printf("%-16s %-10s %6s %3d %8s %8s %10s %10s %10s %4s %s\n",
                    c.baseline ? "-" : c.basis.c_str(), kw::modelDisplayName(c.model).c_str(),
                    c.baseline ? "-" : std::to_string(c.degree).c_str(), c.delays,
                    dim(o.dims.basisDim).c_str(), dim(o.dims.liftedDim).c_str(), valid.c_str(),
                    scoreText(o.train, o.status).c_str(), scoreText(o.test, o.status).c_str(),
                    c.best ? "*" : "", status.c_str());
    }
}

} // namespace

int runSweepCommand(const QStringList& arguments) {
    // The options depend on the plugins (see runFitCommand).
    const auto registry = makeRegistry(pluginDirsOf(arguments));
    const ParameterOptions parameters(*registry, {"degree", "delays"});
    QCommandLineParser parser;
    addSweepOptions(parser, parameters);
    parseOrThrow(parser, arguments, 1, 1);
    const bool json = parser.isSet(QStringLiteral("json"));
    const bool quiet = parser.isSet(QStringLiteral("quiet"));

    const koopman::SweepRequest request = requestFrom(parser, parameters, *registry);
    const koopman::Session session =
        loadSessionArgument(parser.positionalArguments().at(1), parser);

    koopman::SweepResult result;
    try {
        // Cells done of all, and the one that just finished (several run at once, so "the
        // current cell" is the latest to end).
        ProgressLine line(!quiet && ProgressLine::stderrIsTerminal());
        result = koopman::runSweep(session, request, registry->lookup(),
                                   [&line](int done, int total, const std::string& label) {
                                       line.update("[" + std::to_string(done) + "/" +
                                                       std::to_string(total) + "] " + label,
                                                   total > 0 ? double(done) / total : 0.0);
                                   });
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }

    nlohmann::json document = result.toJson();
    if (parser.isSet(QStringLiteral("report"))) {
        kw::ReportOptions options;
        options.folder = QDir(parser.value(QStringLiteral("report"))).absolutePath().toStdString();
        options.commandLine = commandLine(arguments).toStdString();
        kw::ReportFiles files;
        try {
            files = kw::writeReport(result, session, options);
        } catch (const koopman::InputError& e) {
            throw CliError(e.what());
        }
        for (const auto& w : files.warnings)
            printError(QStringLiteral("warning: ") + QString::fromStdString(w));
        // With --json stdout holds only the JSON document: the path goes there as "report".
        document["report"] = files.folder.string();
    }
    if (json) {
        printJson(document);
    } else {
        printTable(result);
        if (document.contains("report"))
            std::printf("report: %s\n", document["report"].get<std::string>().c_str());
    }
    return 0;
}

} // namespace kwcli
