#pragma once
#include "gui/panels/ResultsPanel.h"
#include "jobs/JobSlot.h"
#include "koopman/data/Part.h"
#include "report/TracePlot.h"

#include <QWidget>

#include <memory>

class QCheckBox;
class QComboBox;
class QCustomPlot;
class QLabel;
class QTabWidget;

namespace kw {

/// @brief The Plots area: measured-versus-model traces of the selected fit (Figs. 3, 5, 6),
/// one panel per output in original units, on the training parts (modeling) or the test
/// parts (prediction) — a toggle — optionally as residuals; the grouped NRMSE bar charts of the
/// last sweep for modeling and prediction (Figs. 2, 4); the NRMSE over the degree (Table 8). Zoom
/// and pan with the mouse, a click on a legend item toggles its series, the cursor read-out shows
/// time and values.
///
/// Traces are simulated by a JobSlot off the GUI thread (a newer selection or toggle
/// supersedes the running simulation); the panel only draws.
class PlotsPanel : public QWidget {
    Q_OBJECT
public:
    explicit PlotsPanel(QWidget* parent = nullptr);

    /// Shows the traces of `entry` on the parts of the current role of `session` (computed
    /// off-thread; the session is shared with the worker, not copied).
    void showEntry(const ResultEntry& entry, std::shared_ptr<const koopman::Session> session);
    /// Modeling (training parts) or prediction (test parts); recomputes the shown traces.
    void setTraceRole(koopman::PartRole role);
    [[nodiscard]] koopman::PartRole traceRole() const;
    /// The traces drawn last (null before any), for tests and the cursor read-out.
    [[nodiscard]] const TraceSet* currentTraces() const { return current_ ? &*current_ : nullptr; }
    /// The read-out for time `t` on output panel `output`: nearest sample's time and values.
    [[nodiscard]] QString readoutAt(double t, int output) const;
    /// Redraws the sweep figures.
    void showSweep(const koopman::SweepResult& result);
    /// Forgets everything shown (another session was opened): the traces (a simulation still
    /// running is dropped), the sweep's bar charts and the NRMSE over ρ.
    void clear();

    /// What the panel shows, as a workspace saves it: {"tab": index, "traces": "prediction"
    /// or "modeling", "residual": bool}.
    [[nodiscard]] nlohmann::json state() const;
    /// Restores a state(); returns "" or a message naming the field.
    [[nodiscard]] QString setState(const nlohmann::json& state);

    [[nodiscard]] QCustomPlot* tracePlot() const { return traces_; }
    [[nodiscard]] QCustomPlot* modelingBars() const { return modelingBars_; }
    [[nodiscard]] QCustomPlot* predictionBars() const { return predictionBars_; }
    [[nodiscard]] QCustomPlot* degreePlot() const { return degree_; }
    [[nodiscard]] QList<QCustomPlot*> plots() const;
    [[nodiscard]] QTabWidget* tabs() const { return tabs_; }
    /// True while traces are being simulated (scripted screenshots wait for them).
    [[nodiscard]] bool tracesPending() const { return traceJob_.isBusy(); }
    /// Incremented each time traces arrive (tests wait on tracesShown).
    [[nodiscard]] int tracesShownCount() const { return tracesShown_; }

signals:
    void tracesShown();
    void errorOccurred(const QString& message);

private:
    void startTraceJob();
    void drawTraces();
    void setUpInteraction(QCustomPlot* plot);

    QTabWidget* tabs_;
    QCustomPlot* traces_;
    QCustomPlot* modelingBars_;
    QCustomPlot* predictionBars_;
    QCustomPlot* degree_;
    QComboBox* role_;
    QCheckBox* residual_;
    QLabel* cursor_;
    /// The entry shown, as a sweep cell: the sweep's own cell (shared with the sweep result),
    /// or one made for a single fit. Shared with the worker, like the session.
    std::shared_ptr<const koopman::SweepCell> cell_;
    std::shared_ptr<const koopman::Session> session_;
    std::optional<TraceSet> current_;
    JobSlot traceJob_;
    int tracesShown_ = 0;
};

} // namespace kw
