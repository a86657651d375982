#include "report/ReportWriter.h"

#include "report/AnalysisPlots.h"
#include "report/FigureSupport.h"
#include "report/NrmseBarChart.h"
#include "report/Provenance.h"
#include "report/ResultsCsv.h"
#include "report/RidgePathPlot.h"
#include "report/SweepTables.h"
#include "report/TracePlot.h"

#include "koopman/Error.h"
#include "koopman/data/SessionIo.h"

#include <qcustomplot.h>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <system_error>

namespace kw {

namespace reportfile {
std::string barChart(bool prediction, int delays) {
    return std::string(prediction ? "fig-prediction-nrmse-d" : "fig-modeling-nrmse-d") +
           std::to_string(delays);
}
std::string ridgePath(int delays) { return "fig-ridge-path-d" + std::to_string(delays); }
std::string traces(const std::string& modelId) {
    std::string name = modelDisplayName(modelId);
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return std::isalnum(c) ? char(std::tolower(c)) : '-'; });
    return "fig-traces-" + name;
}
} // namespace reportfile

namespace {

void write(ReportFiles& files, const std::string& name, const std::string& text) {
    const auto path = files.folder / name;
    try {
        koopman::writeFileAtomically(path, text);
    } catch (const std::exception& e) {
        throw koopman::InputError("report: cannot write " + path.string() + ": " + e.what());
    }
    files.files.push_back(path);
}

std::string tablesMarkdown(const koopman::SweepResult& result, const Provenance& provenance,
                           const std::string& sessionName) {
    std::ostringstream s;
    s << "# Degree sweep of session '" << sessionName << "'\n\n";
    for (const auto& table : sweepTables(result))
        s << toMarkdown(table) << '\n';
    s << provenance.toMarkdown();
    return s.str();
}

std::string tablesLatex(const koopman::SweepResult& result, const Provenance& provenance) {
    std::ostringstream s;
    s << "% Koopman Workbench sweep tables: \\input{} them into a document.\n";
    for (const auto& table : sweepTables(result))
        s << toLatex(table) << '\n';
    s << provenance.toLatex();
    return s.str();
}

void writeFigures(ReportFiles& files, const koopman::SweepResult& result,
                  const koopman::Session& session, const ReportOptions& options) {
    QCustomPlot plot;
    const bool koopman = !koopmanModels(result).empty();
    for (int d : sweptDelays(result)) {
        if (!koopman)
            break;
        for (bool prediction : {false, true}) {
            fillNrmseBarChart(&plot, result, d, prediction);
            const auto base = files.folder / reportfile::barChart(prediction, d);
            savePlot(&plot, base, options.figureWidth, options.figureHeight);
            files.files.push_back(base.string() + ".png");
            files.files.push_back(base.string() + ".pdf");
        }
        if (!result.request.ridges.empty()) { // the regularization path of a λ grid
            fillRidgePathPlot(&plot, result, d);
            const auto base = files.folder / reportfile::ridgePath(d);
            const int panels = std::max<int>(1, int(koopmanModels(result).size()));
            savePlot(&plot, base, options.figureWidth,
                     options.figureHeight / 2 + options.figureHeight / 2 * panels);
            files.files.push_back(base.string() + ".png");
            files.files.push_back(base.string() + ".pdf");
        }
    }
    // Poles and Bode of the best models (docs/analysis.md).
    for (auto& f : writeAnalysisFigures(result, session, files.folder, options.figureWidth,
                                        options.figureHeight, files.warnings))
        files.files.push_back(std::move(f));
    if (koopman::partsOf(session, koopman::PartRole::Test).empty()) {
        files.warnings.push_back("report: the session has no test part, so no trace figure");
        return;
    }
    for (const koopman::SweepCell* cell : traceCells(result)) {
        try {
            fillTracePlot(&plot, computeTraces(*cell, session, koopman::PartRole::Test));
        } catch (const koopman::InputError& e) {
            files.warnings.push_back(e.what());
            continue;
        }
        const auto base = files.folder / reportfile::traces(cell->model);
        const int height = options.figureHeight / 2 + options.figureHeight / 2 *
                                                          std::max(1, session.outputCount());
        savePlot(&plot, base, options.figureWidth, height);
        files.files.push_back(base.string() + ".png");
        files.files.push_back(base.string() + ".pdf");
    }
}

} // namespace

ReportFiles writeReport(const koopman::SweepResult& result, const koopman::Session& session,
                        const ReportOptions& options) {
    ReportFiles files;
    files.folder = options.folder;
    std::error_code error;
    std::filesystem::create_directories(options.folder, error);
    if (error || !std::filesystem::is_directory(options.folder))
        throw koopman::InputError("report: cannot create folder " + options.folder.string() +
                                  (error ? ": " + error.message() : std::string()));

    const Provenance provenance = makeProvenance(session, result.request, options.commandLine);
    nlohmann::json json = result.toJson();
    json["session"] = session.name;
    json["provenance"] = provenance.toJson();
    write(files, reportfile::resultsJson, json.dump(2) + "\n");
    write(files, reportfile::resultsCsv, resultsCsv(result, session));
    write(files, reportfile::tablesMd, tablesMarkdown(result, provenance, session.name));
    write(files, reportfile::tablesTex, tablesLatex(result, provenance));
    if (options.figures)
        writeFigures(files, result, session, options);
    return files;
}

} // namespace kw
