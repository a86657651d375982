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
#include "koopman/data/SafeInput.h"
#include "koopman/data/SessionIo.h"

#include <qcustomplot.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fcntl.h>
#include <random>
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

namespace fs = std::filesystem;

/// A file a report writes (or a leftover of an interrupted one): a folder holding only
/// these may be replaced by a new report.
bool isReportFile(const std::string& name) {
    const auto endsWith = [&](const char* tail) {
        const std::string t(tail);
        return name.size() >= t.size() && name.compare(name.size() - t.size(), t.size(), t) == 0;
    };
    return name == reportfile::resultsJson || name == reportfile::resultsCsv ||
           name == reportfile::tablesMd || name == reportfile::tablesTex ||
           (name.rfind("fig-", 0) == 0 && (endsWith(".png") || endsWith(".pdf"))) ||
           name.rfind(".", 0) == 0; // the temporaries of writeFileAtomically
}

/// Checks that `target` is missing, empty or a previous report (so that swapping the new
/// report in loses nothing of the user's).
void checkReplaceable(const fs::path& target) {
    std::error_code ec;
    if (!fs::exists(target, ec))
        return;
    if (!fs::is_directory(target, ec))
        throw koopman::InputError("report: " + target.string() + " exists and is not a folder");
    for (const fs::directory_entry& e : fs::directory_iterator(target, ec)) {
        const std::string name = e.path().filename().string();
        if (!isReportFile(name) || e.is_directory(ec))
            throw koopman::InputError(
                "report: folder " + koopman::printable(target.string()) + " holds '" +
                koopman::printable(name, koopman::kMaxQuotedChars) +
                "', which is not a report's; give a new or empty folder, or a previous report's");
    }
    if (ec)
        throw koopman::InputError("report: cannot list folder " + target.string() + ": " +
                                  ec.message());
}

/// Puts the finished report `temp` where `target` is, whole: an atomic exchange where the
/// file system offers one (renameat2 RENAME_EXCHANGE), else a rename aside of the old report.
void swapIn(const fs::path& temp, const fs::path& target) {
    std::error_code ec;
    if (!fs::exists(target, ec)) {
        fs::rename(temp, target, ec);
        if (ec)
            throw koopman::InputError("report: cannot move the report into " + target.string() +
                                      ": " + ec.message());
        return;
    }
#ifdef RENAME_EXCHANGE
    if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
        fs::remove_all(temp, ec); // now the old report
        return;
    }
#endif
    const fs::path old = temp.string() + "-old";
    fs::rename(target, old, ec);
    if (!ec)
        fs::rename(temp, target, ec);
    if (ec) {
        std::error_code ignored;
        if (!fs::exists(target, ignored))
            fs::rename(old, target, ignored);
        throw koopman::InputError("report: cannot replace " + target.string() + ": " +
                                  ec.message());
    }
    fs::remove_all(old, ec);
}

ReportFiles writeInto(const koopman::SweepResult& result, const koopman::Session& session,
                      const ReportOptions& options, const fs::path& folder);

} // namespace

ReportFiles writeReport(const koopman::SweepResult& result, const koopman::Session& session,
                        const ReportOptions& options) {
    // The report is written into a temporary sibling folder and swapped in whole, so the
    // folder holds exactly the new report: no figure of an older sweep is left beside it,
    // and an interrupted run leaves the old report as it was.
    fs::path target = fs::absolute(options.folder).lexically_normal();
    if (target.filename().empty())
        target = target.parent_path();
    checkReplaceable(target);
    std::error_code error;
    fs::create_directories(target.parent_path(), error);
    const fs::path temp =
        target.parent_path() / ("." + target.filename().string() + ".report-" +
                                std::to_string(std::random_device{}()));
    fs::create_directory(temp, error);
    if (error || !fs::is_directory(temp))
        throw koopman::InputError("report: cannot create folder " + target.string() +
                                  (error ? ": " + error.message() : std::string()));
    ReportFiles files;
    try {
        files = writeInto(result, session, options, temp);
        swapIn(temp, target);
    } catch (...) {
        std::error_code ignored;
        fs::remove_all(temp, ignored);
        throw;
    }
    files.folder = target;
    const std::string from = temp.string();
    for (fs::path& f : files.files) {
        const std::string p = f.string();
        if (p.rfind(from, 0) == 0)
            f = target.string() + p.substr(from.size());
    }
    return files;
}

namespace {

ReportFiles writeInto(const koopman::SweepResult& result, const koopman::Session& session,
                      const ReportOptions& options, const fs::path& folder) {
    ReportFiles files;
    files.folder = folder;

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

} // namespace

} // namespace kw
