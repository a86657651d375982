#pragma once
/// @file ModelOverlay.h
/// @brief The live model overlay of the Serial panel (issue 14 item 5): the chosen saved
/// model, checked against the connected rig's channels and Ts, predicts every recorded sample
/// one step and h steps ahead (koopman::OnlinePredictor, on its own thread through
/// OverlayWorker); the predictions are drawn by LiveRunPlots and the running NRMSE (or why
/// nothing is drawn) shown in a line above them. The GUI thread only loads the file and draws.
#include "gui/serial/OverlayWorker.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/protocol/RigDescription.h"

#include <QObject>
#include <QString>
#include <QThread>

#include <functional>
#include <memory>

namespace kw::serial {
class Recorder;
}

namespace kw {

class ElidedLabel;
class LiveRunPlots;
class ModelChooser;

class ModelOverlay : public QObject {
    Q_OBJECT
public:
    ModelOverlay(ModelChooser* chooser, LiveRunPlots* plots, ElidedLabel* scores,
                 QObject* parent = nullptr);
    ~ModelOverlay() override;

    /// The plugins saved models are rebuilt with (the main window's registry).
    void setPlugins(koopman::PluginLookup plugins);
    /// The fit selected in the main window, as a saved model made on demand (`make`, null:
    /// none), offered in the chooser as `label`.
    void offerFitted(const QString& label, std::function<koopman::SavedModel()> make);
    /// The identified rig: a model whose channels or Ts differ is refused, naming them.
    void setRig(const koopman::protocol::RigDescription& rig);
    /// Feeds the recorder's samples to the worker (queued; the recorder lives on its thread).
    void listenTo(kw::serial::Recorder* recorder);
    /// A run starts: an empty history, an empty score, fresh overlay graphs.
    void startRun();
    /// True when a model is chosen, loaded and fits the rig (or no rig is known yet).
    [[nodiscard]] bool active() const { return model_ != nullptr && problem_.isEmpty(); }
    [[nodiscard]] QString problem() const { return problem_; }

private:
    void load(const QString& path);
    void check();
    void restart();
    void onPredicted(const kw::OverlayPoint& point);
    void onFailed(unsigned generation, const QString& reason);
    void showProblem(const QString& text);
    void showScores(const QString& text);
    [[nodiscard]] QString scoreText(const koopman::OnlinePrediction& p) const;

    ModelChooser* chooser_;
    LiveRunPlots* plots_;
    ElidedLabel* scores_;
    koopman::PluginLookup plugins_;
    std::function<koopman::SavedModel()> fitted_;
    bool havePlugins_ = false;
    std::shared_ptr<const koopman::SavedModel> model_;
    QString problem_;
    bool haveRig_ = false;
    koopman::protocol::RigDescription rig_;
    unsigned generation_ = 0;
    QThread thread_;
    OverlayWorker* worker_ = nullptr; ///< lives on thread_, deleted there
};

} // namespace kw
