// koopman-cli sweep: Algorithm 1 over every combination (CONTRACT.md), with an optional report.
#include "cli/CliSupport.h"
#include "cli/Commands.h"
#include "cli/ParameterOptions.h"
#include "cli/ProgressLine.h"
#include "cli/SweepOutput.h"
#include "registry/HostMachineRate.h"

#include "koopman/BuildInfo.h"
#include "koopman/Error.h"
#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/Sweep.h"
#include "koopman/evaluation/SweepParts.h"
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
    opt("shard", "Fit only shard I of N: the cells at positions I-1, I-1+N, ... of the "
                 "documented order (a cluster's array task; docs/cluster.md). Needs --out.",
        "I/N");
    opt("out", "With --shard: write the shard's cells (and its best models) to PART.json "
               "for koopman-cli merge.", "PART.json");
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

/// "I/N" with 1 <= I <= N.
koopman::SweepShard shardOption(const QString& text) {
    const QStringList parts = text.split(QLatin1Char('/'));
    bool okIndex = false, okCount = false;
    const int index = parts.size() == 2 ? parts[0].toInt(&okIndex) : 0;
    const int count = parts.size() == 2 ? parts[1].toInt(&okCount) : 0;
    if (!okIndex || !okCount || count < 1 || index < 1 || index > count || count > 100000)
        throw CliError("--shard: expected I/N with 1 <= I <= N (e.g. 2/8), got '" +
                       text.toStdString() + "'");
    return {index, count};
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
    const bool shard = p.isSet(QStringLiteral("shard"));
    if (shard)
        r.shard = shardOption(p.value(QStringLiteral("shard")));
    if (shard != p.isSet(QStringLiteral("out")))
        throw CliError(shard ? "--shard needs --out PART.json (the part koopman-cli merge reads)"
                             : "--out is the part of a shard: give --shard I/N with it");
    if (shard && p.isSet(QStringLiteral("report")))
        throw CliError("--report: a shard writes only its part (--out); the report comes from "
                       "koopman-cli merge PART.json... --report DIR");
    return r;
}

/// A shard's PART.json (koopman::sweepPartJson), written atomically, and a one-line summary.
int writePart(const koopman::SweepResult& result, const koopman::Session& session,
              const QCommandLineParser& parser, const QStringList& arguments) {
    if (result.cancelled)
        throw CliError("the shard was cancelled: no part written");
    const QString out = parser.value(QStringLiteral("out"));
    const nlohmann::json part = koopman::sweepPartJson(
        result, session, sessionIdentity(session, parser.positionalArguments().at(1)), KW_VERSION,
        commandLine(arguments).toStdString());
    try {
        koopman::writeFileAtomically(out.toStdString(), part.dump() + "\n");
    } catch (const std::exception& e) {
        throw CliError("--out: cannot write " + out.toStdString() + ": " + e.what());
    }
    const std::string shard = std::to_string(result.request.shard.index) + "/" +
                              std::to_string(result.request.shard.count);
    if (parser.isSet(QStringLiteral("json")))
        printJson({{"shard", shard},
                   {"cells", result.cells.size()},
                   {"cells_total", result.totalCells},
                   {"out", out.toStdString()},
                   {"seconds", result.seconds}});
    else
        std::printf("shard %s: %zu of %zu cells -> %s\n", shard.c_str(), result.cells.size(),
                    result.totalCells, out.toLocal8Bit().constData());
    return 0;
}

} // namespace

int runSweepCommand(const QStringList& arguments) {
    // The options depend on the plugins (see runFitCommand).
    const auto registry = makeRegistry(pluginDirsOf(arguments));
    const ParameterOptions parameters(*registry, {"degree", "delays"});
    QCommandLineParser parser;
    addSweepOptions(parser, parameters);
    parseOrThrow(parser, arguments, 1, 1);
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

    if (request.shard.count > 1 || parser.isSet(QStringLiteral("out")))
        return writePart(result, session, parser, arguments);
    return writeSweepOutcome(result, session, parser, arguments);
}

} // namespace kwcli
