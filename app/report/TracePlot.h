#pragma once
/// @file TracePlot.h
/// @brief The paper's Figs. 3, 5 and 6: measured against model outputs on the test data,
/// in original units, one panel per output. Computing the traces (a free run of the fitted
/// model, koopman::simulateTraces) is separate from drawing them, so the GUI can compute
/// them off the GUI thread and draw them itself.
#include "koopman/data/Part.h"
#include "koopman/data/Session.h"
#include "koopman/evaluation/Sweep.h"

#include <QString>
#include <QVector>

#include <optional>
#include <string>
#include <vector>

class QCustomPlot;
class QCPRange;

namespace kw {

/// @brief Measured and simulated outputs over the test (or training) parts, laid end to end,
/// with the names the plot shows: koopman::OutputTraces (the one trace builder, in core)
/// converted for QCustomPlot. See koopman::OutputTraces for the layout: a row of NaN values
/// separates the parts, `predicted` is NaN where the model does not predict.
struct TraceSet {
    QString title;                   ///< "KLM (monomial, ρ = 3, d = 1): test NRMSE 0.081"
    QString modelName;               ///< legend entry of the model line
    std::vector<QString> axisLabels; ///< per output: "angle (deg)"
    QVector<double> time;            ///< s
    std::vector<QVector<double>> measured;  ///< per output, original units
    std::vector<QVector<double>> predicted; ///< per output, original units
    bool diverged = false;
    std::optional<double> divergedAtTime; ///< s, on the concatenated axis
};

/// Free run of the cell's fitted model (outcome.model, unscaled with outcome.scaling) on
/// every part of `role` in `session`: the test parts for the report's figures and the GUI's
/// prediction view, the training parts for the GUI's modeling view (the title then names the
/// modeling NRMSE). Throws InputError when the cell kept no model or the session has no part
/// of that role.
[[nodiscard]] TraceSet computeTraces(const koopman::SweepCell& cell,
                                     const koopman::Session& session, koopman::PartRole role);

/// The value range of one output's panel: the measured trace's finite range padded by 5 %,
/// widened by the model's values at most one measured span beyond it (a diverging free run
/// must not autoscale the axis to its blow-up and flatten the measurement).
[[nodiscard]] QCPRange valueRange(const QVector<double>& measured, const QVector<double>& predicted);

/// Clears `plot` and draws the traces: one panel per output, time in s on the bottom axis;
/// a diverged model gets a dotted line and "model diverged here" at the bottom of the panel
/// where its free run stopped.
void fillTracePlot(QCustomPlot* plot, const TraceSet& traces);

/// For each Koopman model of the sweep, its best-scoring cell (the best cells of all its
/// bases and delay counts ranked by validation NRMSE — the test parts stay out of every
/// choice), then the baseline of the same delay count; only cells that kept their model.
[[nodiscard]] std::vector<const koopman::SweepCell*>
traceCells(const koopman::SweepResult& result);

} // namespace kw
