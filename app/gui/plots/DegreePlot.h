#pragma once
/// @file DegreePlot.h
/// @brief "NRMSE over ρ" (the paper's Table 8 as a figure): one line per (basis, model) of a
/// sweep, its prediction NRMSE at each degree.
class QCustomPlot;

namespace koopman {
struct SweepResult;
}

namespace kw {

/// Draws the sweep's cells with `delays` delays. Readable with up to five bases × three
/// models: the colour says the basis, the line style and marker the model; the NRMSE axis
/// is logarithmic (one diverging-but-finite cell must not squash the rest); ρ ticks are
/// whole numbers.
void fillDegreePlot(QCustomPlot* plot, const koopman::SweepResult& result, int delays);

} // namespace kw
