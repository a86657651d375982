#include "gui/serial/OverlayWorker.h"

#include <utility>

namespace kw {

namespace {

koopman::Vector toVector(const QVector<double>& v) {
    koopman::Vector out(v.size());
    for (int i = 0; i < v.size(); ++i)
        out(i) = v[i];
    return out;
}

} // namespace

void OverlayWorker::begin(std::shared_ptr<const koopman::SavedModel> model, int horizon,
                          double samplePeriod, unsigned generation) {
    generation_ = generation;
    samplePeriod_ = samplePeriod;
    any_ = false;
    predictor_.reset();
    if (!model)
        return;
    try {
        predictor_ = std::make_unique<koopman::OnlinePredictor>(*model, horizon);
    } catch (const std::exception& e) {
        emit failed(generation, QString::fromUtf8(e.what()));
    }
}

void OverlayWorker::onSample(qulonglong, double t, const QVector<double>& duties,
                             const QVector<double>&, const QVector<double>& outputs) {
    if (!predictor_)
        return;
    // Dropped samples leave a hole in time: the history before it is not the model's ζ.
    if (any_ && samplePeriod_ > 0.0 && t - lastT_ > 1.5 * samplePeriod_)
        predictor_->cut();
    lastT_ = t;
    any_ = true;
    try {
        OverlayPoint point;
        point.generation = generation_;
        point.t = t;
        point.prediction = predictor_->push(toVector(duties), toVector(outputs));
        emit predicted(point);
    } catch (const std::exception& e) {
        predictor_.reset();
        emit failed(generation_, QString::fromUtf8(e.what()));
    }
}

} // namespace kw
