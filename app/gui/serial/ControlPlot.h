#pragma once
/// @file ControlPlot.h
/// @brief The Control tab's live plot: per output the reference over the whole run (dashed),
/// the measured output so far (solid) and the last plan's prediction over the horizon (dotted,
/// from the sample it starts at), on one time axis that spans the run. Only draws: the
/// prediction is computed on the recorder's thread (MpcInputPolicy's plan listener).
#include "koopman/Types.h"

#include <QStringList>
#include <QTimer>
#include <QVector>
#include <QWidget>

#include <vector>

class QCPGraph;
class QCustomPlot;

namespace kw {

class ControlPlot : public QWidget {
    Q_OBJECT
public:
    explicit ControlPlot(QWidget* parent = nullptr);

    /// A new run of `samples` samples every `ts` s for outputs `names` (in `unit`): the
    /// reference (one row a sample, held past its end) drawn at once, the rest empty.
    void startRun(const QStringList& names, const QString& unit, const koopman::Matrix& reference,
                  double ts, koopman::Index samples);
    /// The outputs measured at t.
    void addMeasured(double t, const QVector<double>& outputs);
    /// The last plan's outputs: row i is the sample first + i.
    void showPrediction(koopman::Index first, const koopman::Matrix& outputs);
    /// Draws what came since the last draw now (otherwise at most every 100 ms).
    void replotNow();

private:
    void dirty();

    QCustomPlot* plot_ = nullptr;
    std::vector<QCPGraph*> reference_, measured_, predicted_; ///< per output
    double ts_ = 0.1;
    double end_ = 1.0;
    bool dirty_ = false;
    QTimer replot_;
};

} // namespace kw
