#pragma once
/// @file AnalysisPlots.h
/// @brief The figures of a model analysis (docs/analysis.md): the eigenvalues against the unit
/// circle, the Bode magnitude and phase of each input–output pair, the error-versus-horizon
/// curve and the residual correlations with their 99 % band. Each fills a QCustomPlot* so the
/// GUI's Analysis tab draws the same figures the report saves.
#include "koopman/analysis/ModelAnalysis.h"
#include "koopman/data/Session.h"
#include "koopman/evaluation/Sweep.h"

#include <QString>

#include <filesystem>
#include <string>
#include <vector>

class QCustomPlot;

namespace kw {

/// The eigenvalues (crosses) and the unit circle in the complex plane; the axes keep one
/// scale (call keepPolePlotSquare once on a widget that is resized).
void fillPolePlot(QCustomPlot* plot, const koopman::ModelAnalysis& analysis, const QString& title);
/// Keeps the pole plot's x and y scales equal whenever the widget is laid out again.
void keepPolePlotSquare(QCustomPlot* plot);
/// Magnitude (dB) and unwrapped phase (deg) over log f, one line per input–output pair.
/// An empty plot with the analysis' note when the model has no frequency response.
void fillBodePlot(QCustomPlot* plot, const koopman::ModelAnalysis& analysis, const QString& title);
/// NRMSE over h = 1 … H (needs analysis.horizon).
void fillHorizonPlot(QCustomPlot* plot, const koopman::ModelAnalysis& analysis,
                     const QString& title);
/// One panel per output: the residual autocorrelation and the cross-correlation with each
/// input over the lags, with the ±band lines (needs analysis.residuals).
void fillResidualPlot(QCustomPlot* plot, const koopman::ModelAnalysis& analysis,
                      const QString& title);

/// The analysis of a sweep cell's fitted model on `session` (its Ts and test parts when
/// `withSession`). Throws InputError when the cell kept no model.
[[nodiscard]] koopman::ModelAnalysis analyzeCell(const koopman::SweepCell& cell,
                                                 const koopman::Session& session, bool withSession);

/// "KLM (monomial, ρ = 3, d = 1)" / "SSM (d = 1)".
[[nodiscard]] QString cellName(const koopman::SweepCell& cell);

/// The report's analysis figures: for each cell of traceCells(result) with a state matrix, a
/// pole plot `fig-poles-<model>` and, for a linear model, a Bode plot `fig-bode-<model>`, as
/// PNG and PDF. Returns the files written; `warnings` gets what could not be analysed.
std::vector<std::filesystem::path> writeAnalysisFigures(const koopman::SweepResult& result,
                                                        const koopman::Session& session,
                                                        const std::filesystem::path& folder,
                                                        int width, int height,
                                                        std::vector<std::string>& warnings);

} // namespace kw
