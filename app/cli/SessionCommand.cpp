// koopman-cli session SESSION [--json]: open a session, print its runs and channels (and the
// plugins found), the first thing a user does with new data.
#include "cli/CliSupport.h"
#include "cli/Commands.h"

#include "koopman/data/Part.h"
#include "koopman/data/SafeInput.h"
#include "koopman/data/SessionIo.h"

#include <cstdio>

namespace kwcli {

namespace {

const char* roleName(const koopman::Run& run) {
    switch (run.role) {
    case koopman::RunRole::Train: return "train";
    case koopman::RunRole::Test: return "test";
    case koopman::RunRole::Split: return "split";
    }
    return "?";
}

nlohmann::json channelsJson(const koopman::ChannelList& list) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& c : list)
        out.push_back({{"name", c.name}, {"unit", c.unit}});
    return out;
}

void printChannels(const char* title, const koopman::ChannelList& list) {
    std::printf("%-8s", title);
    for (const auto& c : list)
        std::printf(" %s [%s]", koopman::printable(c.name).c_str(),
                    c.unit.empty() ? "-" : koopman::printable(c.unit).c_str());
    std::printf("%s\n", list.empty() ? " (none)" : "");
}

} // namespace

int runSessionCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral("Open a session and describe it."));
    parser.addPositionalArgument(QStringLiteral("SESSION"),
                                 QStringLiteral("Session folder, session.json, .csv or .mat."));
    addCsvColumnOptions(parser);
    addPluginDirOption(parser);
    addJsonOption(parser);
    parseOrThrow(parser, arguments, 1, 1);
    const QString path = parser.positionalArguments().at(1);
    const koopman::Session session = loadSessionArgument(path, parser);
    const auto train = koopman::partsOf(session, koopman::PartRole::Train);
    const auto test = koopman::partsOf(session, koopman::PartRole::Test);
    const auto registry = makeRegistry(parser);

    if (parser.isSet(QStringLiteral("json"))) {
        nlohmann::json runs = nlohmann::json::array();
        for (const auto& r : session.runs) {
            nlohmann::json e{{"name", r.name},
                             {"role", roleName(r)},
                             {"samples", r.samples()},
                             {"usable", r.usable()},
                             {"problem", r.usable() ? nlohmann::json(nullptr)
                                                    : nlohmann::json(r.problem)}};
            if (r.role == koopman::RunRole::Split)
                e["split"] = r.split;
            if (!r.gaps.empty())
                e["gaps"] = r.gaps;
            runs.push_back(e);
        }
        nlohmann::json plugins;
        for (const char* kind : {"basis", "model"}) {
            nlohmann::json ids = nlohmann::json::array();
            for (const kw::PluginEntry* e : registry->entries(kind))
                ids.push_back(e->metadata.id);
            plugins[kind] = ids;
        }
        printJson({{"name", session.name},
                   {"sample_period", session.samplePeriod},
                   {"median_sample_period", koopman::medianSamplePeriod(session)},
                   {"inputs", channelsJson(session.inputs)},
                   {"outputs", channelsJson(session.outputs)},
                   {"aux", channelsJson(session.aux)},
                   {"runs", runs},
                   {"train_parts", train.size()},
                   {"test_parts", test.size()},
                   {"plugins", plugins},
                   {"warnings", session.warnings}});
        return 0;
    }
    std::printf("Session  %s  (%s)\n", koopman::printable(session.name).c_str(),
                koopman::printable(path.toStdString()).c_str());
    std::printf("Ts       %.6g s nominal, %.6g s median\n", session.samplePeriod,
                koopman::medianSamplePeriod(session));
    printChannels("Inputs", session.inputs);
    printChannels("Outputs", session.outputs);
    printChannels("Aux", session.aux);
    std::printf("Runs     %zu (%zu training parts, %zu test parts)\n", session.runs.size(),
                train.size(), test.size());
    for (const auto& r : session.runs) {
        std::printf("  %-16s %-6s %7lld samples", koopman::printable(r.name).c_str(),
                    roleName(r), static_cast<long long>(r.samples()));
        if (r.role == koopman::RunRole::Split)
            std::printf("  split at %zu", r.split);
        if (!r.gaps.empty())
            std::printf("  %zu gap(s)", r.gaps.size());
        if (!r.usable())
            std::printf("  UNUSABLE: %s", r.problem.c_str());
        std::printf("\n");
    }
    std::printf("Plugins  bases: %s\n         models: %s\n", registry->knownIds("basis").c_str(),
                registry->knownIds("model").c_str());
    return 0;
}

} // namespace kwcli
