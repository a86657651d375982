#include "gui/serial/ModelOverlay.h"

#include "gui/panels/ElidedLabel.h"
#include "gui/serial/LiveRunPlots.h"
#include "gui/serial/ModelChooser.h"
#include "koopman/evaluation/SavedModel.h"
#include "serial/Recorder.h"

#include <QFileInfo>
#include <QStringList>

namespace kw {

namespace {

koopman::ChannelList channelsOf(const std::vector<koopman::protocol::ChannelLine>& lines) {
    koopman::ChannelList out;
    for (const auto& c : lines)
        out.push_back({c.name, c.unit});
    return out;
}

QString number(const std::optional<double>& v) {
    return v ? QString::number(*v, 'g', 3) : QStringLiteral("—");
}

} // namespace

ModelOverlay::ModelOverlay(ModelChooser* chooser, LiveRunPlots* plots, ElidedLabel* scores,
                           QObject* parent)
    : QObject(parent), chooser_(chooser), plots_(plots), scores_(scores) {
    scores_->setObjectName(QStringLiteral("overlayNrmse"));
    qRegisterMetaType<kw::OverlayPoint>();
    thread_.setObjectName(QStringLiteral("model-overlay"));
    worker_ = new OverlayWorker;
    worker_->moveToThread(&thread_);
    connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    connect(worker_, &OverlayWorker::predicted, this, &ModelOverlay::onPredicted);
    connect(worker_, &OverlayWorker::failed, this, &ModelOverlay::onFailed);
    thread_.start();
    connect(chooser_, &ModelChooser::modelChanged, this, &ModelOverlay::load);
    connect(chooser_, &ModelChooser::horizonChanged, this, &ModelOverlay::restart);
    showScores(tr("No model chosen (Excitation page): only the measurements are drawn."));
}

ModelOverlay::~ModelOverlay() {
    thread_.quit();
    thread_.wait(); // the worker is deleted on its thread as it finishes
}

void ModelOverlay::setPlugins(koopman::PluginLookup plugins) {
    plugins_ = std::move(plugins);
    havePlugins_ = true;
}

void ModelOverlay::offerFitted(const QString& label, std::function<koopman::SavedModel()> make) {
    fitted_ = std::move(make);
    chooser_->setFitted(fitted_ ? label : QString());
}

void ModelOverlay::load(const QString& path) {
    model_.reset();
    problem_.clear();
    if (path == ModelChooser::kFitted) {
        try {
            if (!fitted_)
                throw std::runtime_error("no fit is selected");
            model_ = std::make_shared<const koopman::SavedModel>(fitted_());
        } catch (const std::exception& e) {
            showProblem(tr("The selected fit is not usable: %1").arg(QString::fromUtf8(e.what())));
            restart();
            return;
        }
    } else if (!path.isEmpty()) {
        try {
            if (!havePlugins_)
                throw std::runtime_error("no model plugins are loaded");
            model_ = std::make_shared<const koopman::SavedModel>(
                koopman::loadSavedModelFile(path.toStdString(), plugins_));
        } catch (const std::exception& e) {
            showProblem(tr("%1 not loaded: %2")
                            .arg(QFileInfo(path).fileName(), QString::fromUtf8(e.what())));
            restart();
            return;
        }
    }
    check();
}

void ModelOverlay::setRig(const koopman::protocol::RigDescription& rig) {
    rig_ = rig;
    haveRig_ = true;
    check();
}

void ModelOverlay::check() {
    problem_.clear();
    if (model_ && haveRig_) {
        try {
            koopman::checkRigMatchesModel(*model_, channelsOf(rig_.inputs),
                                          channelsOf(rig_.outputs), rig_.identity.samplePeriod);
        } catch (const std::exception& e) {
            showProblem(tr("Model refused for this rig: %1").arg(QString::fromUtf8(e.what())));
        }
    }
    if (problem_.isEmpty())
        chooser_->setProblem(QString());
    restart();
}

// Shown twice: where the model is chosen, and in red above the live plots it is missing from.
void ModelOverlay::showProblem(const QString& text) {
    problem_ = text;
    chooser_->setProblem(text);
    scores_->setStyleSheet(QStringLiteral("QLabel { color: #b00020; }"));
    scores_->setFullText(text);
}

void ModelOverlay::showScores(const QString& text) {
    scores_->setStyleSheet(QString());
    scores_->setFullText(text);
}

void ModelOverlay::listenTo(kw::serial::Recorder* recorder) {
    connect(recorder, &kw::serial::Recorder::sampleRecorded, worker_, &OverlayWorker::onSample,
            Qt::QueuedConnection);
}

void ModelOverlay::startRun() {
    restart();
}

// Every change (a model, a horizon, a run) is a new generation: the worker starts from an
// empty history, and points still on their way from the previous one are dropped.
void ModelOverlay::restart() {
    const unsigned generation = ++generation_;
    const int h = chooser_->horizon();
    const std::shared_ptr<const koopman::SavedModel> model = active() ? model_ : nullptr;
    plots_->setOverlay(model ? h : 0);
    if (model)
        showScores(tr("NRMSE one-step — · %1-step —").arg(h));
    else if (problem_.isEmpty())
        showScores(tr("No model chosen (Excitation page): only the measurements are drawn."));
    const double ts = haveRig_ ? rig_.identity.samplePeriod : 0.0;
    QMetaObject::invokeMethod(
        worker_, [w = worker_, model, h, ts, generation] { w->begin(model, h, ts, generation); },
        Qt::QueuedConnection);
}

void ModelOverlay::onPredicted(const kw::OverlayPoint& point) {
    if (point.generation != generation_)
        return;
    plots_->addPrediction(point.t, point.prediction.oneStep, point.prediction.hStep);
    showScores(scoreText(point.prediction));
}

void ModelOverlay::onFailed(unsigned generation, const QString& reason) {
    if (generation != generation_)
        return;
    showProblem(tr("Model overlay stopped: %1").arg(reason));
}

QString ModelOverlay::scoreText(const koopman::OnlinePrediction& p) const {
    const int h = chooser_->horizon();
    QStringList parts;
    const std::size_t n = p.oneStepNrmse.size();
    for (std::size_t j = 0; j < n; ++j) {
        const QString text =
            tr("one-step %1 · %2-step %3")
                .arg(number(p.oneStepNrmse[j]))
                .arg(h)
                .arg(number(j < p.hStepNrmse.size() ? p.hStepNrmse[j] : std::nullopt));
        const QString name =
            j < rig_.outputs.size() ? QString::fromStdString(rig_.outputs[j].name) : QString();
        parts << (n > 1 && !name.isEmpty() ? name + QStringLiteral(": ") + text : text);
    }
    return tr("NRMSE ") + parts.join(QStringLiteral("; "));
}

} // namespace kw
