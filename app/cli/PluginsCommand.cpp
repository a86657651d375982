// koopman-cli plugins [--json]: what the registry found, and what it skipped and why.
#include "cli/CliSupport.h"
#include "cli/Commands.h"

#include <cstdio>

namespace kwcli {

int runPluginsCommand(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral("List the basis and model plugins."));
    addPluginDirOption(parser);
    addJsonOption(parser);
    parseOrThrow(parser, arguments);
    const auto registry = makeRegistry(parser);

    if (parser.isSet(QStringLiteral("json"))) {
        nlohmann::json doc;
        for (const char* kind : {"basis", "model"}) {
            nlohmann::json list = nlohmann::json::array();
            for (const kw::PluginEntry* e : registry->entries(kind)) {
                nlohmann::json m = e->metadata.toJson();
                m["path"] = e->path.toStdString();
                list.push_back(m);
            }
            doc[std::string(kind) == "basis" ? "bases" : "models"] = list;
        }
        nlohmann::json skipped = nlohmann::json::array();
        for (const kw::PluginLoadError& err : registry->errors())
            skipped.push_back({{"path", err.path.toStdString()}, {"reason", err.reason.toStdString()}});
        doc["skipped"] = skipped;
        nlohmann::json warnings = nlohmann::json::array();
        for (const QString& w : registry->warnings())
            warnings.push_back(w.toStdString());
        doc["warnings"] = warnings;
        nlohmann::json path = nlohmann::json::array();
        for (const QString& d : registry->searchPath())
            path.push_back(d.toStdString());
        doc["search_path"] = path;
        printJson(doc);
        return 0;
    }
    for (const char* kind : {"basis", "model"}) {
        std::printf("%s plugins:\n", std::string(kind) == "basis" ? "Basis" : "Model");
        const auto entries = registry->entries(kind);
        if (entries.empty())
            std::printf("  (none)\n");
        for (const kw::PluginEntry* e : entries)
            std::printf("  %-16s %-28s %s\n", e->metadata.id.c_str(), e->metadata.name.c_str(),
                        qPrintable(e->path));
    }
    if (!registry->errors().empty()) {
        std::printf("Skipped:\n");
        for (const kw::PluginLoadError& err : registry->errors())
            std::printf("  %s: %s\n", qPrintable(err.path), qPrintable(err.reason));
    }
    return 0;
}

} // namespace kwcli
