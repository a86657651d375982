#include "gui/serial/ControlTab.h"

#include "gui/panels/ElidedLabel.h"
#include "gui/serial/ControlPlot.h"
#include "gui/serial/ModelChooser.h"
#include "gui/serial/RecordingFolder.h"
#include "gui/serial/RunNames.h"
#include "koopman/Error.h"
#include "koopman/control/KoopmanMpc.h"
#include "koopman/control/ReferenceGenerator.h"
#include "koopman/data/RecordingStore.h"
#include "serial/MpcInputPolicy.h"

#include <QAbstractSpinBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QStandardPaths>
#include <QVBoxLayout>

#include <cmath>
#include <limits>

namespace kw {
namespace {

const QString kGenerated = QStringLiteral("\u0001generated:"); // never a file path

/// Where the shipped references are: installed beside the binary (share/), else the source
/// tree this build was made from; empty when neither exists.
QString referencesFolder() {
    const QString installed =
        QDir(QCoreApplication::applicationDirPath())
            .filePath(QStringLiteral("../share/koopman-workbench/references"));
    if (QFileInfo(installed).isDir())
        return QDir::cleanPath(installed);
#ifdef KW_SOURCE_REFERENCES
    if (QFileInfo(QStringLiteral(KW_SOURCE_REFERENCES)).isDir())
        return QStringLiteral(KW_SOURCE_REFERENCES);
#endif
    return {};
}

std::vector<koopman::RigChannel> rigChannels(const std::vector<koopman::protocol::ChannelLine>& l) {
    std::vector<koopman::RigChannel> out;
    for (const auto& c : l)
        out.push_back({c.name, c.unit, c.min, c.max});
    return out;
}

/// "Y1,Y2,…" with "-" for none; empty text: no bounds. `none` is ±infinity.
std::vector<double> boundList(const QString& field, const QString& text, std::size_t outputs,
                              double none) {
    const QString trimmed = text.trimmed();
    if (trimmed.isEmpty())
        return {};
    std::vector<double> values;
    for (const QString& part : trimmed.split(QLatin1Char(','))) {
        const QString v = part.trimmed();
        const bool dash = v == QLatin1String("-");
        bool ok = dash;
        const double x = dash ? none : v.toDouble(&ok);
        if (!ok || (!dash && !std::isfinite(x)))
            throw koopman::InputError(
                QObject::tr("%1: '%2' is not a number or -").arg(field, v).toStdString());
        values.push_back(x);
    }
    if (values.size() != outputs)
        throw koopman::InputError(QObject::tr("%1: %2 values for %3 outputs")
                                      .arg(field)
                                      .arg(values.size())
                                      .arg(outputs)
                                      .toStdString());
    return values;
}

QString what(const std::exception& e) {
    return QString::fromUtf8(e.what());
}

} // namespace

ControlTab::ControlTab(QWidget* parent) : QWidget(parent) {
    buildUi();
    check();
}

ControlTab::~ControlTab() = default;

void ControlTab::buildUi() {
    // The setup scrolls in its own area so that the buttons, the result and the plot stay on
    // screen in a laptop's dock (1366×768: about 250 px of page height).
    auto* page = new QVBoxLayout(this);
    page->setContentsMargins(0, 0, 0, 0);
    page->setSpacing(2);
    auto* setupArea = new QScrollArea(this);
    setupArea->setObjectName(QStringLiteral("controlSetup"));
    setupArea->setWidgetResizable(true);
    setupArea->setFrameShape(QFrame::NoFrame);
    setupArea->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setupArea->setMinimumHeight(56);
    auto* setup = new QWidget(setupArea);
    auto* grid = new QGridLayout(setup);
    grid->setContentsMargins(2, 4, 2, 2);
    grid->setVerticalSpacing(2);
    chooser_ = new ModelChooser(this);
    chooser_->configure(QStringLiteral("control"),
                        tr("The Koopman model (KLM, or KBM) the controller plans with: the fit "
                           "selected in Results or a saved MODEL.json"),
                        tr("Nₚ = "),
                        tr("Prediction horizon Nₚ: how many samples ahead each plan looks"));
    grid->addWidget(chooser_, 0, 0, 1, 4);

    referenceBox_ = new QComboBox(this);
    referenceBox_->setObjectName(QStringLiteral("controlReference"));
    referenceBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    referenceBox_->setMinimumContentsLength(8);
    referenceBox_->setToolTip(tr("Generated inside the range the model's training data covered "
                                 "(koopman::generateReference), or a REF.csv (the …)"));
    const std::pair<const char*, QString> shapes[] = {{"steps", tr("steps (generated)")},
                                                      {"sine", tr("sine (generated)")},
                                                      {"circle", tr("circle (generated)")},
                                                      {"figure8", tr("figure-eight (generated)")}};
    for (const auto& [id, label] : shapes)
        referenceBox_->addItem(label, kGenerated + QLatin1String(id));
    openReference_ = new QPushButton(tr("…"), this);
    openReference_->setObjectName(QStringLiteral("controlReferenceOpen"));
    openReference_->setToolTip(tr("Choose a REF.csv (the shipped ones: resources/references)"));
    openReference_->setFixedWidth(
        openReference_->fontMetrics().horizontalAdvance(QStringLiteral("……")) + 16);
    auto* referenceRow = new QHBoxLayout;
    referenceRow->addWidget(referenceBox_, 1);
    referenceRow->addWidget(openReference_);
    grid->addWidget(new QLabel(tr("Reference"), this), 1, 0);
    grid->addLayout(referenceRow, 1, 1, 1, 3);

    const auto spin = [this](const char* name, double lo, double hi, double value, int decimals,
                             const QString& suffix, const QString& tip) {
        auto* s = new QDoubleSpinBox(this);
        s->setObjectName(QLatin1String(name));
        s->setRange(lo, hi);
        s->setDecimals(decimals);
        s->setValue(value);
        s->setSuffix(suffix);
        s->setToolTip(tip);
        return s;
    };
    // ControlWeights' defaults (METHOD.md §10): Q = I, R = 0.01 I, S = I.
    q_ = spin("controlQ", 0.0, 1e4, 1.0, 3, QString(), tr("Output weight q: Q = q·I"));
    r_ = spin("controlR", 0.0, 1e4, 0.01, 3, QString(), tr("Input weight r: R = r·I"));
    s_ = spin("controlS", 0.0, 1e4, 1.0, 3, QString(), tr("Input-rate weight s: S = s·I"));
    settle_ = spin("controlSettle", 0.0, 1e4, 10.0, 1, tr(" s"),
                   tr("Tracking is scored from t ≥ settle; a generated reference holds its "
                      "first value this long"));
    duration_ = spin("controlDuration", 0.0, 1e5, 0.0, 1, tr(" s"),
                     tr("Length of the run (0: the reference's; past its end its last value "
                        "is held)"));
    duration_->setSpecialValueText(tr("reference's"));
    yMin_ = new QLineEdit(this);
    yMin_->setObjectName(QStringLiteral("controlYMin"));
    yMax_ = new QLineEdit(this);
    yMax_->setObjectName(QStringLiteral("controlYMax"));
    for (QLineEdit* e : {yMin_, yMax_}) {
        e->setPlaceholderText(tr("none"));
        e->setToolTip(tr("Optional output bounds, one value per output in its unit, - for "
                         "none (soft: docs/control.md \"Output bounds\")"));
    }
    session_ = new QLineEdit(this);
    session_->setObjectName(QStringLiteral("controlSession"));
    session_->setPlaceholderText(tr("control session folder (created from the rig if new)"));
    session_->setToolTip(tr("A control run records the reference as aux channels, so it goes "
                            "into a control session of the rig, not into an excitation one"));
    run_ = new QLineEdit(QStringLiteral("ctl-01"), this);
    run_->setObjectName(QStringLiteral("controlRun"));
    const auto field = [this, grid](int row, int pair, const QString& text, QWidget* w) {
        grid->addWidget(new QLabel(text, this), row, 2 * pair);
        grid->addWidget(w, row, 2 * pair + 1);
    };
    field(2, 0, tr("q"), q_);
    field(2, 1, tr("r"), r_);
    field(3, 0, tr("s"), s_);
    field(3, 1, tr("Settle"), settle_);
    field(4, 0, tr("y-min"), yMin_);
    field(4, 1, tr("y-max"), yMax_);
    field(5, 0, tr("Duration"), duration_);
    field(5, 1, tr("Run"), run_);
    grid->addWidget(new QLabel(tr("Session"), this), 6, 0);
    grid->addWidget(session_, 6, 1, 1, 3);
    grid->setRowStretch(7, 1); // room left over goes below the rows, not between them
    grid->setColumnStretch(1, 1);
    grid->setColumnStretch(3, 1);
    setupArea->setWidget(setup);
    page->addWidget(setupArea, 2);
    setupArea_ = setupArea;
    // The wheel scrolls the setup; it changes a field only once the field has the focus (a
    // weight silently turned to 0 by scrolling past it would make another controller).
    QList<QWidget*> wheeled;
    for (QWidget* w : setup->findChildren<QAbstractSpinBox*>())
        wheeled << w;
    for (QWidget* w : setup->findChildren<QComboBox*>())
        wheeled << w;
    for (QWidget* w : wheeled) {
        w->setFocusPolicy(Qt::StrongFocus); // not focused by the wheel
        w->installEventFilter(this);
    }

    start_ = new QPushButton(tr("Start control"), this);
    start_->setObjectName(QStringLiteral("controlStart"));
    stop_ = new QPushButton(tr("Stop"), this);
    stop_->setObjectName(QStringLiteral("controlStop"));
    stop_->setToolTip(tr("Ends the run now; it is kept (the emergency stop still sends SAFE)"));
    // In a laptop's dock the setup and a readable plot do not fit one above the other: after
    // a run the page shows the run's plot, and this button the setup in its place.
    setupToggle_ = new QPushButton(tr("Setup"), this);
    setupToggle_->setObjectName(QStringLiteral("controlSetupToggle"));
    setupToggle_->setCheckable(true);
    setupToggle_->setToolTip(tr("Shows the run's setup in place of the last run's plot"));
    setupToggle_->setVisible(false); // nothing to show in its place before the first run
    auto* buttons = new QHBoxLayout;
    buttons->addWidget(start_, 1);
    buttons->addWidget(stop_, 1);
    buttons->addWidget(setupToggle_);
    buttons->setContentsMargins(2, 0, 2, 0);
    page->addLayout(buttons);
    problemLabel_ = new ElidedLabel(1, this); // the whole reason in its tooltip
    problemLabel_->setObjectName(QStringLiteral("controlProblem"));
    result_ = new ElidedLabel(2, this);
    result_->setObjectName(QStringLiteral("controlResult"));
    page->addWidget(problemLabel_);
    page->addWidget(result_);
    plot_ = new ControlPlot(this);
    page->addWidget(plot_, 3);
    // Hidden until the first run: an empty plot and "no run yet" would take the room the
    // setup needs to show all its rows at once in a laptop's dock.
    plot_->setVisible(false);
    result_->setVisible(false);
    connect(setupToggle_, &QPushButton::toggled, this, [this](bool setup) {
        setupArea_->setVisible(setup);
        plot_->setVisible(!setup);
    });

    connect(chooser_, &ModelChooser::modelChanged, this, &ControlTab::loadModel);
    connect(chooser_, &ModelChooser::horizonChanged, this, &ControlTab::check);
    connect(openReference_, &QPushButton::clicked, this, &ControlTab::browseReference);
    connect(referenceBox_, &QComboBox::currentIndexChanged, this, &ControlTab::check);
    for (QDoubleSpinBox* s : {q_, r_, s_, settle_, duration_})
        connect(s, &QDoubleSpinBox::valueChanged, this, &ControlTab::check);
    for (QLineEdit* e : {yMin_, yMax_, session_, run_})
        connect(e, &QLineEdit::textEdited, this, &ControlTab::check);
    connect(start_, &QPushButton::clicked, this, &ControlTab::start);
    connect(stop_, &QPushButton::clicked, this, &ControlTab::stopRequested);
}

bool ControlTab::eventFilter(QObject* watched, QEvent* event) {
    if (event->type() == QEvent::Wheel) {
        auto* w = qobject_cast<QWidget*>(watched);
        if (w && !w->hasFocus()) {
            QCoreApplication::sendEvent(setupArea_->viewport(), event);
            return true;
        }
    }
    return QWidget::eventFilter(watched, event);
}

void ControlTab::setPlugins(koopman::PluginLookup plugins) {
    plugins_ = std::move(plugins);
    havePlugins_ = true;
}

void ControlTab::offerFitted(const QString& label, std::function<koopman::SavedModel()> make) {
    fitted_ = std::move(make);
    fittedLabel_ = label;
    chooser_->setFitted(fitted_ ? label : QString()); // re-loads when the entry is chosen
}

void ControlTab::loadModel(const QString& path) {
    model_.reset();
    modelProblem_.clear();
    try {
        if (path == ModelChooser::kFitted) {
            if (!fitted_)
                throw std::runtime_error("no fit is selected");
            model_ = std::make_shared<const koopman::SavedModel>(fitted_());
        } else if (!path.isEmpty()) {
            if (!havePlugins_)
                throw std::runtime_error("no model plugins are loaded");
            model_ = std::make_shared<const koopman::SavedModel>(
                koopman::loadSavedModelFile(path.toStdString(), plugins_));
        }
        // A KNM, the SSM or a kernel-route fit is refused here, with the reason, once.
        if (model_)
            (void)koopman::liftedPredictorOf(*model_);
    } catch (const std::exception& e) {
        model_.reset();
        modelProblem_ = path == ModelChooser::kFitted
                            ? tr("The selected fit can not control: %1").arg(what(e))
                            : tr("%1 can not control: %2").arg(QFileInfo(path).fileName(), what(e));
    }
    chooser_->setProblem(modelProblem_);
    check();
}

void ControlTab::browseReference() {
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Reference (REF.csv)"), referencesFolder(),
                                     tr("References (*.csv);;All files (*)"));
    if (!path.isEmpty())
        chooseReferenceFile(path);
}

void ControlTab::chooseReferenceFile(const QString& path) {
    int at = referenceBox_->findData(path);
    if (at < 0) {
        referenceBox_->addItem(QFileInfo(path).fileName(), path);
        at = referenceBox_->count() - 1;
        referenceBox_->setItemData(at, path, Qt::ToolTipRole);
    }
    referenceBox_->setCurrentIndex(at);
    check();
}

void ControlTab::setSessionFolder(const QString& folder) {
    openSession_ = folder;
    session_->setText(proposeFolder(folder));
    check();
}

void ControlTab::setRig(const koopman::protocol::RigDescription& rig, const QString& path,
                        kw::serial::Recorder* recorder) {
    connect(recorder, &kw::serial::Recorder::sampleRecorded, this,
            [this](qulonglong, double t, const QVector<double>&, const QVector<double>&,
                   const QVector<double>& outputs) { onSample(t, outputs); });
    connect(recorder, &kw::serial::Recorder::runFinished, this, &ControlTab::onRunFinished);
    rig_ = rig;
    haveRig_ = true;
    rigPath_ = path;
    if (!openSession_.isEmpty() && !mine_)
        session_->setText(proposeFolder(openSession_));
    check();
}

void ControlTab::setPanelState(bool canStart, bool recording) {
    canStart_ = canStart;
    panelRecording_ = recording;
    start_->setEnabled(canStart_ && problem_.isEmpty() && haveRig_);
    stop_->setEnabled(mine_ && recording);
    for (QWidget* w :
         std::initializer_list<QWidget*>{chooser_, referenceBox_, openReference_, q_, r_, s_,
                                         settle_, duration_, yMin_, yMax_, session_, run_})
        w->setEnabled(!recording);
    // During its run the setup is read-only: the page shows the plot.
    if (recording && mine_)
        setupToggle_->setChecked(false);
    setupToggle_->setEnabled(!(recording && mine_));
}

double ControlTab::samplePeriod() const {
    if (haveRig_)
        return rig_.identity.samplePeriod;
    return model_ && model_->samplePeriod > 0.0 ? model_->samplePeriod : 0.1;
}

double ControlTab::runSeconds() const {
    if (duration_->value() > 0.0)
        return duration_->value();
    return static_cast<double>(reference_.samples()) * samplePeriod();
}

koopman::ControlWeights ControlTab::weights() const {
    koopman::ControlWeights w;
    w.horizon = chooser_->horizon();
    w.q = q_->value();
    w.r = r_->value();
    w.s = s_->value();
    if (w.q + w.r + w.s <= 0.0)
        throw koopman::InputError("q, r and s are all 0: the plan would be undetermined");
    const std::size_t n = model_ ? model_->outputs.size() : 0;
    const double inf = std::numeric_limits<double>::infinity();
    w.outputMin = boundList(tr("y-min"), yMin_->text(), n, -inf);
    w.outputMax = boundList(tr("y-max"), yMax_->text(), n, inf);
    // One side given alone: the other is "none" for every output.
    if (w.outputMin.empty() && !w.outputMax.empty())
        w.outputMin.assign(n, -inf);
    if (w.outputMax.empty() && !w.outputMin.empty())
        w.outputMax.assign(n, inf);
    return w;
}

koopman::Reference ControlTab::makeReference() const {
    const QString data = referenceBox_->currentData().toString();
    if (!data.startsWith(kGenerated))
        return koopman::readReferenceCsv(data.toStdString(), model_->outputs, samplePeriod());
    koopman::ReferenceRequest request;
    request.shape = koopman::referenceShapeFromString(data.mid(kGenerated.size()).toStdString());
    request.ts = samplePeriod();
    request.settle = settle_->value();
    if (duration_->value() > 0.0)
        request.duration = std::max(request.ts, duration_->value() - request.settle);
    return koopman::generateReference(request, model_->outputs, model_->scaling.outputs())
        .reference;
}

koopman::RecordingSource ControlTab::controlSource() const {
    // What the Recorder makes of a run with MpcInputPolicy: the rig, then ref_<output> aux.
    koopman::RecordingSource source = kw::serial::recordingSourceOf(rig_);
    for (const auto& c : rig_.outputs)
        source.aux.push_back({"ref_" + c.name, c.unit});
    return source;
}

QString ControlTab::proposeFolder(const QString& open) const {
    if (!haveRig_ || open.isEmpty())
        return open;
    const koopman::RecordingSource source = controlSource();
    const auto fits = [&source](const QString& folder) {
        try {
            (void)koopman::checkRecordingTarget(folder.toStdString(), source);
            return true;
        } catch (const std::exception&) {
            return false;
        }
    };
    if (QFileInfo(QDir(open).filePath(QStringLiteral("session.json"))).isFile() && fits(open))
        return open; // already a control session of this rig
    QDir parent = QFileInfo(open).absoluteDir();
    if (!QFileInfo(parent.absolutePath()).isWritable()) // an installed demo
        parent = QDir(QDir(QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation))
                          .filePath(QStringLiteral("Koopman Workbench")));
    const QString stem =
        rigFolderStem(QString::fromStdString(rig_.identity.name)) + QStringLiteral("-control");
    for (int i = 1;; ++i) {
        const QString candidate =
            parent.filePath(i == 1 ? stem : QStringLiteral("%1-%2").arg(stem).arg(i));
        if (!QFileInfo::exists(candidate) || fits(candidate))
            return candidate;
    }
}

void ControlTab::showProblem(const QString& text) {
    problem_ = text;
    problemLabel_->setFullText(text);
    problemLabel_->setStyleSheet(QStringLiteral("QLabel { color: #b00020; }"));
}

void ControlTab::check() {
    if (mine_)
        return; // the run's settings are fixed while it runs
    QString why;
    reference_ = {};
    if (!modelProblem_.isEmpty())
        why = modelProblem_;
    else if (!model_)
        why = tr("Choose a model: the fit selected in Results, or a MODEL.json (…).");
    if (why.isEmpty()) {
        try {
            reference_ = makeReference();
        } catch (const std::exception& e) {
            QString reason = what(e); // the generator's own messages start "reference: "
            if (reason.startsWith(QStringLiteral("reference: ")))
                reason.remove(0, 11);
            why = tr("Reference: %1").arg(reason);
        }
    }
    koopman::ControlWeights w;
    if (why.isEmpty()) {
        try {
            w = weights();
        } catch (const std::exception& e) {
            why = what(e); // names the field (y-min, y-max) or the weights
        }
    }
    if (why.isEmpty() && !haveRig_)
        why = tr("Connect a rig (Rig page) to run the controller on it.");
    if (why.isEmpty()) {
        try {
            // What MpcInputPolicy::begin checks once the run starts, here before Start.
            (void)koopman::mpcSettingsFor(*model_, rig_.identity.name, rig_.identity.samplePeriod,
                                          rigChannels(rig_.inputs), rigChannels(rig_.outputs), w);
        } catch (const std::exception& e) {
            why = tr("Refused for this rig: %1").arg(what(e));
        }
    }
    // Also under the model row, wrapped: the line above the plot has room for one line only.
    chooser_->setProblem(modelProblem_.isEmpty() && why.startsWith(tr("Refused")) ? why
                                                                                  : modelProblem_);
    if (why.isEmpty() && std::lround(runSeconds() / samplePeriod()) <= 1)
        why = tr("Duration: the run needs more than one sample.");
    const QString folder = session_->text().trimmed();
    if (why.isEmpty()) {
        sessionRuns_.clear();
        try {
            if (folder.isEmpty())
                throw koopman::InputError("choose a folder");
            for (const std::string& r :
                 koopman::checkRecordingTarget(folder.toStdString(), controlSource()))
                sessionRuns_ << QString::fromStdString(r);
            const QString proposed = nextFreeRunName(run_->text().trimmed(), sessionRuns_, folder);
            if (proposed != run_->text())
                run_->setText(proposed);
            koopman::checkRecordingRunName(run_->text().toStdString());
        } catch (const std::exception& e) {
            why = tr("Session: %1").arg(what(e));
        }
    }
    showProblem(why);
    if (why.isEmpty()) {
        problemLabel_->setStyleSheet(QString());
        problemLabel_->setFullText(
            tr("Start runs %1 on %2: %3 samples (%4 s) into %5.")
                .arg(run_->text(), QString::fromStdString(rig_.identity.name))
                .arg(std::lround(runSeconds() / samplePeriod()))
                .arg(runSeconds())
                .arg(folder));
    }
    setPanelState(canStart_, panelRecording_);
}

void ControlTab::start() {
    check();
    if (!problem_.isEmpty() || !canStart_ || !model_)
        return;
    kw::serial::MpcRunSpec spec;
    spec.model = *model_;
    spec.reference = reference_;
    spec.weights = weights();
    spec.settle = settle_->value();
    const QString source = referenceBox_->currentData().toString();
    const QString modelFile = chooser_->modelFile();
    spec.details = {{"model", modelFile == ModelChooser::kFitted ? fittedLabel_.toStdString()
                                                                 : modelFile.toStdString()},
                    {"reference", source.startsWith(kGenerated)
                                      ? "generated " + source.mid(kGenerated.size()).toStdString()
                                      : source.toStdString()},
                    {"rig", "serial port " + rigPath_.toStdString() + ", real time (workbench)"},
                    {"budget", kw::serial::kRealTimeBudgetFraction * samplePeriod()}};
    policy_ = std::make_shared<kw::serial::MpcInputPolicy>(std::move(spec));
    const int generation = ++generation_;
    // Called on the recorder's thread; the plot is drawn on this one.
    policy_->setPlanListener([this, generation](const koopman::PlannedOutputs& planned) {
        QMetaObject::invokeMethod(
            this,
            [this, generation, planned] {
                if (generation == generation_)
                    plot_->showPrediction(planned.first, planned.outputs);
            },
            Qt::QueuedConnection);
    });
    kw::serial::RecordingPlan plan;
    plan.session = session_->text().trimmed().toStdString();
    plan.run = run_->text().toStdString();
    plan.duration = runSeconds();
    plan.role = koopman::RunRole::Test;
    plan.keepLink = true;
    plan.inputs = policy_;
    QStringList names;
    for (const auto& c : model_->outputs)
        names << QString::fromStdString(c.name);
    mine_ = true;
    emit startRequested(plan); // the panel starts it now, or does not (then it is not ready)
    if (!panelRecording_) {
        // Nothing was sent: the page stays as it was (the setup, or the last run's plot).
        mine_ = false;
        // Not a problem_ of the setup: Start stays usable for when the rig is ready again.
        problemLabel_->setFullText(
            tr("The rig is not ready for a run: %1 was not started.").arg(run_->text()));
        problemLabel_->setStyleSheet(QStringLiteral("QLabel { color: #b00020; }"));
        setPanelState(canStart_, panelRecording_);
        return;
    }
    // The recorder starts on its own thread (queued), so no sample comes before this.
    const double ts = samplePeriod();
    result_->setVisible(true);
    setupToggle_->setVisible(true);
    setupToggle_->setChecked(false);
    setupArea_->setVisible(false); // (when the toggle was unchecked already)
    plot_->setVisible(true);
    plot_->startRun(
        names, rig_.outputs.empty() ? QString() : QString::fromStdString(rig_.outputs.front().unit),
        reference_.values, ts, std::lround(plan.duration / ts));
    result_->setFullText(tr("Running %1 …").arg(run_->text()));
    problemLabel_->setStyleSheet(QString());
    problemLabel_->setFullText(tr("%1 runs on %2: Stop (or the emergency stop) ends it, kept.")
                                   .arg(run_->text(), rigPath_));
    setPanelState(canStart_, panelRecording_);
}

void ControlTab::onSample(double t, const QVector<double>& outputs) {
    if (mine_)
        plot_->addMeasured(t, outputs);
}

void ControlTab::onRunFinished(const kw::serial::RecordingOutcome& outcome) {
    if (!mine_)
        return;
    mine_ = false;
    plot_->replotNow();
    const QString run = QString::fromStdString(outcome.run);
    if (!outcome.runCreated) { // refused before START: MpcInputPolicy::begin's reason
        result_->setFullText(tr("%1 not run: %2").arg(run, QString::fromStdString(outcome.reason)));
        emit message(
            tr("control: %1 not run: %2").arg(run, QString::fromStdString(outcome.reason)));
        check();
        return;
    }
    // The recorder is done with the policy (runFinished comes after its last use).
    const koopman::ControlOutcome o = policy_->outcome();
    const QString nrmse = o.trackingNrmse ? QString::number(*o.trackingNrmse, 'g', 4)
                                          : tr("— (the reference's range is 0)");
    const QString text =
        tr("%1: tracking NRMSE %2 (t ≥ %3 s, %4 samples) · solve ms median %5 / max %6 · "
           "late %7 of %8%9")
            .arg(run, nrmse)
            .arg(policy_->spec().settle)
            .arg(o.scored)
            .arg(o.medianMs, 0, 'f', 3)
            .arg(o.maxMs, 0, 'f', 3)
            .arg(o.lateSolves)
            .arg(o.solves)
            .arg(outcome.complete
                     ? QString()
                     : tr(" · incomplete: %1").arg(QString::fromStdString(outcome.reason)));
    result_->setFullText(text);
    emit message(tr("control: %1").arg(text));
    check(); // the run is in the session: the next free name
}

} // namespace kw
