#pragma once
/// @file LiveRunPlots.h
/// @brief The Serial panel's Live page: the duties (the planned excitation dashed under the
/// duties the rig applied), the chamber pressures and the outputs of the run being recorded,
/// on one time axis that spans the whole planned run; with a model chosen (ModelOverlay), its
/// one-step and h-step predictions over the measured outputs.
#include "koopman/Types.h"
#include "koopman/protocol/RigDescription.h"

#include <QStringList>
#include <QVector>
#include <QWidget>

#include <optional>
#include <vector>

class QCPGraph;
class QCustomPlot;

namespace kw {

/// A small plot of the Serial panel: time on x, `yLabel` on y.
[[nodiscard]] QCustomPlot* makeSerialPlot(const QString& yLabel, QWidget* parent);
/// Adds graphs to `plot` in the series colours until it has `count`.
void ensureSerialGraphs(QCustomPlot* plot, int count);
/// The y label of a channel group: its first channel's unit (the names go in the tooltip).
[[nodiscard]] QString unitLabel(const QString& what,
                                const std::vector<koopman::protocol::ChannelLine>& list);

class LiveRunPlots : public QWidget {
    Q_OBJECT
public:
    explicit LiveRunPlots(QWidget* parent = nullptr);

    /// Labels and tooltips from an identified rig's channel table; graphs for its inputs.
    void setChannels(const koopman::protocol::RigDescription& rig);
    /// Graphs 0…m-1 for the plan (dashed), m…2m-1 for the duties applied.
    void resetInputs(int channels);
    /// Draws the planned excitation (one row a sample at `samplePeriod`) dashed; rescales
    /// unless a run is drawing (`rescale` false).
    void showPlan(const koopman::Matrix& plan, double samplePeriod, bool rescale);
    /// A new run: the applied duties, the pressures and the outputs start empty.
    void startRun();
    void addSample(double t, const QVector<double>& duties, const QVector<double>& pressures,
                   const QVector<double>& outputs);
    /// Redraws with time over [0, end]: the plots grow to the right, never rescale in x.
    void replot(double end);

    /// From now on, per output two more graphs "<name> one-step" and "<name> <h>-step" (a
    /// legend names them); the previous ones go. 0: no overlay.
    void setOverlay(int horizon);
    /// A model's predictions of the sample at `t` (absent ones are not drawn).
    void addPrediction(double t, const std::optional<koopman::Vector>& oneStep,
                       const std::optional<koopman::Vector>& hStep);

private:
    void removeOverlay();
    void ensureOverlay(int outputs);

    QCustomPlot* inputs_ = nullptr;
    QCustomPlot* pressures_ = nullptr;
    QCustomPlot* outputs_ = nullptr;
    int channels_ = 0;
    QStringList outputNames_;
    int overlayHorizon_ = 0;
    std::vector<QCPGraph*> oneStep_, hStep_; ///< per output, in outputs_
};

} // namespace kw
