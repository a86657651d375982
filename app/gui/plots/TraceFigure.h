#pragma once
/// @file TraceFigure.h
/// @brief The Traces tab's figure: the paper's Figs. 3, 5 and 6 for the selected cell with
/// the modeling (training parts) and prediction (test parts) runs side by side, and the
/// overlay of two or more compared cells, one coloured line per cell on the one measured
/// trace. The report keeps its own one-column figure (report/TracePlot.h).
#include "report/TracePlot.h"

#include <QString>
#include <QStringList>

#include <vector>

class QCPAxisRect;
class QCustomPlot;

namespace kw {

/// @brief One column of the figure: the traces of every compared cell on one part role.
struct TraceColumn {
    QString heading;             ///< "Modeling (training parts)"; empty: the column has none
    std::vector<TraceSet> cells; ///< one per cell, in the figure's order, on the same parts
};

/// @brief What the Traces tab draws: a title, the cells' legend names, one or two columns.
struct TraceFigure {
    QString title;
    QStringList cellNames; ///< "KLM / monomial / ρ = 3 (d = 1)", one per cell
    std::vector<TraceColumn> columns;
};

/// @brief Where one panel of the figure is: its axis rect, column and output.
struct TracePanelRef {
    QCPAxisRect* rect = nullptr;
    int column = 0;
    int output = 0;
};

/// The legend name of a cell: model / basis / degree and its delays ("SSM (d = 1)").
[[nodiscard]] QString cellDisplayName(const koopman::SweepCell& cell);

/// `traces` as residuals: the measured line at zero, each model line measured − model.
[[nodiscard]] TraceSet residualOf(const TraceSet& traces);

/// Clears `plot` and draws the figure: a title, the legend row, then one column per entry of
/// `figure.columns` (headed by its heading) of one panel per output. Every panel shows the
/// measured trace in black and one line per cell (a single cell: the report's red dashes;
/// several: the colour-blind-safe palette); a diverged cell gets a dotted mark in its colour
/// where its free run stopped. Returns the panels for the cursor read-out.
std::vector<TracePanelRef> fillTraceFigure(QCustomPlot* plot, const TraceFigure& figure);

} // namespace kw
