#pragma once
/// @file ReportWriter.h
/// @brief The report of a sweep, written into one folder: results.json, results.csv,
/// tables.md, tables.tex and the figures (PNG + PDF). Used by `koopman-cli sweep --report`
/// and by the GUI's "export everything".
#include "koopman/data/Session.h"
#include "koopman/evaluation/Sweep.h"

#include <filesystem>
#include <string>
#include <vector>

namespace kw {

struct ReportOptions {
    std::filesystem::path folder;   ///< created when missing
    std::string commandLine;        ///< for the provenance block
    int figureWidth = 900;          ///< pixels (PNG) and points (PDF)
    int figureHeight = 520;         ///< per figure; trace figures add height per output
    bool figures = true;            ///< false: tables and data only (no QApplication needed)
};

struct ReportFiles {
    std::filesystem::path folder;
    std::vector<std::filesystem::path> files; ///< everything written, in order
    std::vector<std::string> warnings;        ///< e.g. a trace that could not be drawn
};

/// Writes the whole report. Figures need a QApplication (QCustomPlot is a widget; the CLI
/// runs on the offscreen platform). Throws koopman::InputError naming the file or folder
/// that cannot be written.
ReportFiles writeReport(const koopman::SweepResult& result, const koopman::Session& session,
                        const ReportOptions& options);

/// The report's file names, for callers and tests that look for them.
namespace reportfile {
inline constexpr const char* resultsJson = "results.json";
inline constexpr const char* resultsCsv = "results.csv";
inline constexpr const char* tablesMd = "tables.md";
inline constexpr const char* tablesTex = "tables.tex";
/// "fig-modeling-nrmse-d1", "fig-prediction-nrmse-d1" (+ .png, .pdf)
[[nodiscard]] std::string barChart(bool prediction, int delays);
/// "fig-ridge-path-d1" (+ .png, .pdf): only for a sweep with a λ grid (--ridges)
[[nodiscard]] std::string ridgePath(int delays);
/// "fig-traces-klm", "fig-traces-ssm" (+ .png, .pdf)
[[nodiscard]] std::string traces(const std::string& modelId);
} // namespace reportfile

} // namespace kw
