#pragma once
#include "gui/plots/TraceFigure.h"
#include "jobs/JobSlot.h"
#include "koopman/data/Part.h"
#include "koopman/data/Session.h"
#include "koopman/evaluation/Sweep.h"

#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

class QCheckBox;
class QComboBox;
class QCustomPlot;

namespace kw {

class ElidedLabel;

/// @brief The Traces tab: measured against model outputs of the selected cell, its modeling
/// run (training parts) and prediction run (test parts) side by side as in the paper's Figs.
/// 3, 5 and 6 — or one of the two alone — optionally as residuals; with two or more cells,
/// their free runs overlaid on the one measured trace. The free runs are simulated on a
/// JobSlot off the GUI thread (a newer selection or layout supersedes the running one); the
/// view only draws.
class TraceView : public QWidget {
    Q_OBJECT
public:
    enum class Layout { SideBySide, Prediction, Modeling };
    using CellList = std::vector<std::shared_ptr<const koopman::SweepCell>>;

    explicit TraceView(QWidget* parent = nullptr);

    /// Simulates and draws `cells` (each kept its model) on `session`; `note` (cells left
    /// out of a comparison) is shown under the plot with the read-out.
    void showCells(CellList cells, std::shared_ptr<const koopman::Session> session,
                   const QString& note = {});
    /// An empty figure under `title` and `message` (a refused fit, a row with no model).
    void showNothing(const QString& title, const QString& message);
    /// Forgets everything shown; a simulation still running is dropped.
    void clear();

    void setLayoutMode(Layout layout);
    [[nodiscard]] Layout layoutMode() const;
    /// One role alone: Modeling for the training parts, Prediction for the test parts.
    void setTraceRole(koopman::PartRole role);
    /// The role of the one-column views; the prediction side by side.
    [[nodiscard]] koopman::PartRole traceRole() const;
    void setResidual(bool residual);
    [[nodiscard]] bool residual() const;

    /// The traces of cell `cell` on `role` drawn last (null when not computed).
    [[nodiscard]] const TraceSet* traces(koopman::PartRole role, int cell = 0) const;
    /// The first cell's traces on traceRole() (null before any).
    [[nodiscard]] const TraceSet* currentTraces() const { return traces(traceRole()); }
    /// How many cells the figure shows.
    [[nodiscard]] int cellCount() const { return int(cells_.size()); }
    /// The read-out at time `t` on output `output` of `role`'s panel: the nearest sample's
    /// time, the measured value and every cell's.
    [[nodiscard]] QString readoutAt(double t, int output, koopman::PartRole role) const;
    [[nodiscard]] QString readoutAt(double t, int output) const {
        return readoutAt(t, output, traceRole());
    }
    /// The text under the plot (read-out, notes, errors).
    [[nodiscard]] QString footerText() const;

    [[nodiscard]] QCustomPlot* plot() const { return plot_; }
    [[nodiscard]] bool pending() const { return job_.isBusy(); }
    [[nodiscard]] int shownCount() const { return shown_; }

signals:
    void tracesShown();
    void errorOccurred(const QString& message);

private:
    struct Computed {
        std::optional<std::vector<TraceSet>> modeling;
        std::optional<std::vector<TraceSet>> prediction;
    };
    void start();
    void draw();
    [[nodiscard]] TraceFigure figure() const;
    /// The part role of the figure's column `column`.
    [[nodiscard]] koopman::PartRole columnRole(int column) const;

    QComboBox* layout_;
    QCheckBox* residual_;
    QCustomPlot* plot_;
    ElidedLabel* footer_;
    CellList cells_;
    std::shared_ptr<const koopman::Session> session_;
    QString note_;
    std::optional<Computed> computed_;
    std::vector<TracePanelRef> panels_;
    JobSlot job_;
    int shown_ = 0;
};

} // namespace kw
