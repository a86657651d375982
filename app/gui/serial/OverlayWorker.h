#pragma once
/// @file OverlayWorker.h
/// @brief The live model overlay's numerical half: a koopman::OnlinePredictor fed the
/// recorder's samples on a thread of its own, its predictions sent back by queued signal.
/// The GUI thread never predicts (docs/user-guide.md, "Model overlay").
#include "koopman/evaluation/OnlinePredictor.h"

#include <QMetaType>
#include <QObject>
#include <QVector>

#include <memory>

namespace kw {

/// @brief One sample's predictions, tagged with the overlay's generation so that results of
/// a model or horizon the user has since changed are dropped.
struct OverlayPoint {
    unsigned generation = 0;
    double t = 0.0; ///< the sample's time (s), as the recorder reported it
    koopman::OnlinePrediction prediction;
};

/// @brief Lives on the overlay's thread; every call and slot runs there.
class OverlayWorker : public QObject {
    Q_OBJECT
public:
    using QObject::QObject;

    /// Predicts with `model` from the next sample on, from an empty history (null: stops).
    void begin(std::shared_ptr<const koopman::SavedModel> model, int horizon, double samplePeriod,
               unsigned generation);
    /// The recorder's sampleRecorded, queued here: one push to the predictor.
    void onSample(qulonglong row, double t, const QVector<double>& duties,
                  const QVector<double>& pressures, const QVector<double>& outputs);

signals:
    void predicted(const kw::OverlayPoint& point);
    /// The predictor threw (it stops until the next begin()).
    void failed(unsigned generation, const QString& reason);

private:
    std::unique_ptr<koopman::OnlinePredictor> predictor_;
    unsigned generation_ = 0;
    double samplePeriod_ = 0.0;
    double lastT_ = 0.0;
    bool any_ = false;
};

} // namespace kw

Q_DECLARE_METATYPE(kw::OverlayPoint)
