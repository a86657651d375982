#include "cli/SweepOutput.h"

#include "cli/CliSupport.h"
#include "report/Provenance.h"
#include "report/ReportWriter.h"
#include "report/SweepTables.h"

#include "koopman/Error.h"

#include <QDir>
#include <QFileInfo>

#include <cstdio>
#include <filesystem>
#include <string>

namespace kwcli {

namespace {

std::string scoreText(const koopman::PartSetScore& score, koopman::FitStatus status) {
    return kw::nrmseText(score, status);
}

void printTable(const koopman::SweepResult& result) {
    std::printf("%-16s %-10s %6s %3s %8s %8s %10s %10s %10s %4s %s\n", "basis", "model", "degree",
                "d", "N_h", "N", "validation", "train", "test", "best", "status");
    for (const auto& c : result.cells) {
        const auto& o = c.outcome;
        const std::string valid = o.validation ? scoreText(*o.validation, o.status)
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

int writeSweepOutcome(const koopman::SweepResult& result, const koopman::Session& session,
                      const QCommandLineParser& parser, const QStringList& arguments) {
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
    if (parser.isSet(QStringLiteral("json"))) {
        printJson(document);
    } else {
        printTable(result);
        if (document.contains("report"))
            std::printf("report: %s\n", document["report"].get<std::string>().c_str());
    }
    return 0;
}

nlohmann::json sessionIdentity(const koopman::Session& session, const QString& argument) {
    nlohmann::json files = nlohmann::json::array();
    for (const std::string& f : kw::sessionFiles(session))
        files.push_back({{"name", std::filesystem::path(f).filename().string()},
                         {"sha256", kw::sha256OfFile(f)}});
    nlohmann::json inputs = nlohmann::json::array(), outputs = nlohmann::json::array();
    for (const auto& c : session.inputs)
        inputs.push_back(c.name);
    for (const auto& c : session.outputs)
        outputs.push_back(c.name);
    return {{"path", QFileInfo(argument).absoluteFilePath().toStdString()},
            {"name", session.name},
            {"inputs", inputs},
            {"outputs", outputs},
            {"files", files}};
}

} // namespace kwcli
