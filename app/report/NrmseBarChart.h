#pragma once
/// @file NrmseBarChart.h
/// @brief The paper's Figs. 2 and 4: grouped NRMSE bars (groups = Koopman models, bars =
/// bases, each at its best degree), the SSM as a dashed reference line. A diverged, refused
/// or failed cell gets a text label where its bar would be, never a bar of NaN.
#include "koopman/evaluation/Sweep.h"

#include <optional>

class QCustomPlot;

namespace kw {

/// Clears `plot` and fills it for one delay count; `prediction` picks the test parts (Fig.
/// 4) over the training parts (Fig. 2). The plot is not saved or replotted.
void fillNrmseBarChart(QCustomPlot* plot, const koopman::SweepResult& result, int delays,
                       bool prediction);

/// @brief Where a bar stands on the chart's model axis: its centre and width.
struct NrmseBarPlace {
    double key = 0.0;
    double width = 0.0;
};

/// The place of `cell`'s bar in a chart of `cell.delays` delays, or nullopt when the cell is
/// no bar (the SSM, a basis or model outside the sweep, or not its group's best degree).
[[nodiscard]] std::optional<NrmseBarPlace> nrmseBarPlace(const koopman::SweepResult& result,
                                                         const koopman::SweepCell& cell);

/// The cell whose bar (or its "diverged"/"refused" mark) stands at `key` on the chart of
/// `delays` delays, or null between bars (the GUI's click on a bar).
[[nodiscard]] const koopman::SweepCell* nrmseBarCellAt(const koopman::SweepResult& result,
                                                       int delays, double key);

} // namespace kw
