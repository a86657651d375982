// koopman-cli merge: the PART.json of every shard of a sweep (sweep --shard I/N --out) into
// the results, tables and figures of the unsharded sweep (docs/cluster.md).
#include "cli/CliSupport.h"
#include "cli/Commands.h"
#include "cli/SweepOutput.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/evaluation/SweepParts.h"

#include <QCommandLineParser>

#include <string>
#include <vector>

namespace kwcli {

namespace {

void addMergeOptions(QCommandLineParser& p) {
    p.setApplicationDescription(QStringLiteral(
        "Merges the parts of a sharded sweep (sweep ... --shard I/N --out PART.json): checks\n"
        "that all N shards of one grid on one session are given, each exactly once, and\n"
        "prints and writes what the unsharded sweep would (docs/cluster.md)."));
    p.addPositionalArgument(QStringLiteral("merge"), QStringLiteral("The command."));
    p.addPositionalArgument(QStringLiteral("PART.json"),
                            QStringLiteral("The part of every shard (any order)."),
                            QStringLiteral("PART.json..."));
    p.addOption({QStringLiteral("session"),
                 QStringLiteral("The session the shards ran on, when it is not where the parts "
                                "say (another machine's path); its files must be the same."),
                 QStringLiteral("SESSION")});
    p.addOption({QStringLiteral("report"),
                 QStringLiteral("Write tables, CSV/JSON and figures into DIR."),
                 QStringLiteral("DIR")});
    addJsonOption(p);
    addPluginDirOption(p);
    addCsvColumnOptions(p);
}

nlohmann::json withoutPath(nlohmann::json identity) {
    if (identity.is_object())
        identity.erase("path");
    return identity;
}

} // namespace

int runMergeCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    addMergeOptions(parser);
    parseOrThrow(parser, arguments, 1, 1 << 20);
    const auto registry = makeRegistry(parser);

    std::vector<koopman::SweepPartFile> parts;
    nlohmann::json identity;
    try {
        for (const QString& file : parser.positionalArguments().mid(1)) {
            const std::string name = file.toStdString();
            parts.push_back({name, koopman::readJsonFile(name, koopman::kMaxDocumentBytes,
                                                         koopman::printable(name))});
        }
        identity = koopman::commonSessionIdentity(parts);
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }

    // The session itself, for the report's traces and provenance: where the shards read it,
    // or --session; either way its files must be those the shards hashed.
    const QString sessionPath = parser.isSet(QStringLiteral("session"))
                                    ? parser.value(QStringLiteral("session"))
                                    : QString::fromStdString(identity.value("path", std::string()));
    const koopman::Session session = loadSessionArgument(sessionPath, parser);
    const nlohmann::json now = withoutPath(sessionIdentity(session, sessionPath));
    if (now != withoutPath(identity))
        throw CliError(koopman::printable(parts.front().file) + ": the session at " +
                       koopman::printable(sessionPath.toStdString()) +
                       " is not the one the shards ran on (its files or channels differ)");

    koopman::SweepResult result;
    try {
        result = koopman::mergeSweepParts(parts, registry->lookup());
    } catch (const koopman::InputError& e) {
        throw CliError(e.what());
    }
    return writeSweepOutcome(result, session, parser, arguments);
}

} // namespace kwcli
