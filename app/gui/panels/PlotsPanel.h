#pragma once
#include "gui/panels/ResultsPanel.h"
#include "koopman/data/Part.h"
#include "report/TracePlot.h"

#include <QWidget>

#include <memory>
#include <vector>

class QCustomPlot;
class QTabWidget;

namespace kw {

class TraceView;

/// @brief The Plots area: the Traces tab (TraceView: the selected cell's modeling and
/// prediction runs side by side, Figs. 3, 5, 6, or two or more cells overlaid); the grouped
/// NRMSE bar charts of the last sweep for modeling and prediction (Figs. 2, 4), where a click
/// on a bar picks its cell and the selected cells' bars are highlighted; the NRMSE over the
/// degree (Table 8). Zoom and pan with the mouse, a click on a legend item toggles its series.
class PlotsPanel : public QWidget {
    Q_OBJECT
public:
    explicit PlotsPanel(QWidget* parent = nullptr);

    /// Shows the traces of `entry` (see showEntries).
    void showEntry(const ResultEntry& entry, std::shared_ptr<const koopman::Session> session);
    /// Shows the traces of the selected rows: one row alone, or two or more overlaid. A row
    /// draws on its own session (`fallback` when it has none); rows that kept no model, or
    /// ran on another session than the first, are left out of a comparison and named under
    /// the plot. Computed off-thread; the session is shared with the worker, not copied.
    void showEntries(const std::vector<const ResultEntry*>& entries,
                     std::shared_ptr<const koopman::Session> fallback);
    /// One role alone: modeling (training parts) or prediction (test parts).
    void setTraceRole(koopman::PartRole role);
    [[nodiscard]] koopman::PartRole traceRole() const;
    /// The traces drawn last on traceRole() (null before any), for tests and the read-out.
    [[nodiscard]] const TraceSet* currentTraces() const;
    /// The read-out for time `t` on output panel `output`: nearest sample's time and values.
    [[nodiscard]] QString readoutAt(double t, int output) const;
    /// Redraws the sweep figures (the bars' clicks then name this sweep's cells).
    void showSweep(std::shared_ptr<const koopman::SweepResult> result);
    /// Outlines the bars of `cells` on both bar charts (cells that are no bar are skipped).
    void highlightCells(const std::vector<const koopman::SweepCell*>& cells);
    /// The cells whose bars are highlighted now.
    [[nodiscard]] const std::vector<const koopman::SweepCell*>& highlightedCells() const { return highlighted_; }
    /// Forgets everything shown (another session was opened): the traces (a simulation still
    /// running is dropped), the sweep's bar charts and the NRMSE over ρ.
    void clear();

    /// What the panel shows, as a workspace saves it: {"tab": index, "traces": "side by
    /// side", "prediction" or "modeling", "residual": bool}.
    [[nodiscard]] nlohmann::json state() const;
    /// Restores a state(); returns "" or a message naming the field.
    [[nodiscard]] QString setState(const nlohmann::json& state);

    [[nodiscard]] TraceView* traceView() const { return traceView_; }
    [[nodiscard]] QCustomPlot* tracePlot() const;
    [[nodiscard]] QCustomPlot* modelingBars() const { return modelingBars_; }
    [[nodiscard]] QCustomPlot* predictionBars() const { return predictionBars_; }
    [[nodiscard]] QCustomPlot* degreePlot() const { return degree_; }
    [[nodiscard]] QList<QCustomPlot*> plots() const;
    [[nodiscard]] QTabWidget* tabs() const { return tabs_; }
    /// True while traces are being simulated (scripted screenshots wait for them).
    [[nodiscard]] bool tracesPending() const;
    /// Incremented each time traces arrive (tests wait on tracesShown).
    [[nodiscard]] int tracesShownCount() const;

signals:
    void tracesShown();
    void errorOccurred(const QString& message);
    /// A click (not a drag) on a bar, or on the mark where a bar would be, of a bar chart.
    void barClicked(const koopman::SweepCell* cell);

private:
    void setUpInteraction(QCustomPlot* plot);
    void setUpBarClicks(QCustomPlot* bars);
    void drawHighlights(QCustomPlot* bars);

    QTabWidget* tabs_;
    TraceView* traceView_;
    QCustomPlot* modelingBars_;
    QCustomPlot* predictionBars_;
    QCustomPlot* degree_;
    std::shared_ptr<const koopman::SweepResult> sweep_;
    std::vector<const koopman::SweepCell*> highlighted_;
};

} // namespace kw
