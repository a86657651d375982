#include "gui/serial/SerialPanel.h"

#include "gui/panels/ElidedLabel.h"
#include "gui/plots/PlotStyle.h"
#include "gui/serial/ControlTab.h"
#include "gui/serial/LiveRunPlots.h"
#include "gui/serial/ModelChooser.h"
#include "gui/serial/ModelOverlay.h"
#include "gui/serial/RecordingFolder.h"
#include "gui/serial/RigIdentityText.h"
#include "gui/serial/RunNames.h"
#include "koopman/data/RecordingStore.h"
#include "koopman/rigs/Excitation.h"
#include "serial/RigPorts.h"
#include "serial/SerialPortTransport.h"
#include "serial/VirtualRigThread.h"

#include <QAbstractItemView>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTabWidget>
#include <qcustomplot.h>

#include <climits>
#include <cmath>

namespace kw {

namespace {

const QString kVirtualPrefix = QStringLiteral("virtual:");
const QString kPortKey = QStringLiteral("serial/port");

// The core's reason starts with the session.json it read; the panel shows the folder already.
QString reasonWithoutPlace(const QString& reason) {
    const QString marker = QStringLiteral("session.json: ");
    const int at = reason.indexOf(marker);
    QString rest = at >= 0 ? reason.mid(at + marker.size()) : reason;
    if (!rest.isEmpty())
        rest[0] = rest[0].toUpper();
    return rest;
}

} // namespace

SerialPanel::SerialPanel(QWidget* parent) : QWidget(parent) {
    buildUi();
    refreshPorts();
    const QString last = QSettings().value(kPortKey).toString();
    if (!last.isEmpty()) {
        const int i = port_->findData(last);
        if (i >= 0)
            port_->setCurrentIndex(i);
        else
            port_->setEditText(last);
    }
    replotTimer_.setInterval(100); // live plots redraw at most 10 times a second
    connect(&replotTimer_, &QTimer::timeout, this, &SerialPanel::replotLive);
    live_->resetInputs(inputs_);
    updatePreview();
    checkTarget();
}

int SerialPanel::heightForWidth(int) const {
    return minimumSizeHint().height();
}

// recorderThread_ aborts a run in progress ("closed": SAFE sent, the run kept incomplete) and
// joins its thread; the panel only stops listening first. A rig started here goes after it.
SerialPanel::~SerialPanel() {
    dropRecorder();
    virtualRig_.reset();
}

void SerialPanel::setModelPlugins(koopman::PluginLookup plugins) {
    control_->setPlugins(plugins);
    overlay_->setPlugins(std::move(plugins));
}

void SerialPanel::offerFittedModel(const QString& label,
                                   std::function<koopman::SavedModel()> make) {
    control_->offerFitted(label, make);
    overlay_->offerFitted(label, std::move(make));
}

void SerialPanel::setSessionFolder(const QString& folder) {
    session_->setText(folder);
    control_->setSessionFolder(folder);
    checkTarget();
}

void SerialPanel::refreshPorts() {
    const QString current = port_->currentText();
    port_->clear();
    for (const kw::serial::RigPort& p : kw::serial::availableRigPorts()) {
        port_->addItem(
            p.description.isEmpty() ? p.path : QStringLiteral("%1 — %2").arg(p.path, p.description),
            p.path);
        port_->setItemData(port_->count() - 1, p.description, Qt::ToolTipRole);
    }
    for (const char* rig : {"soft2d", "soft3d"}) {
        port_->addItem(tr("virtual rig %1 (started here)").arg(QLatin1String(rig)),
                       kVirtualPrefix + QLatin1String(rig));
        port_->setItemData(port_->count() - 1,
                           tr("Serves a simulated %1 arm on a new pseudo-terminal inside the "
                              "workbench, in real time, and connects to it")
                               .arg(QLatin1String(rig)),
                           Qt::ToolTipRole);
    }
    // The list shows whole entries even when the box is narrow.
    port_->view()->setMinimumWidth(port_->view()->sizeHintForColumn(0) + 24);
    if (!current.isEmpty())
        port_->setCurrentText(current);
}

QString SerialPanel::portPath() const {
    // A listed entry stands for its path (or its virtual rig); anything else is a typed path.
    const int i = port_->findText(port_->currentText());
    if (i >= 0)
        return port_->itemData(i).toString();
    return port_->currentText().trimmed();
}

kw::serial::RecordingPlan SerialPanel::currentPlan() const {
    kw::serial::RecordingPlan plan;
    plan.session = session_->text().toStdString();
    plan.run = run_->text().toStdString();
    plan.duration = duration_->value();
    plan.transition = transition_->value();
    plan.lo = lo_->value();
    plan.hi = hi_->value();
    plan.seed = static_cast<std::uint64_t>(seed_->value());
    plan.role = role_->currentIndex() == 1 ? koopman::RunRole::Test : koopman::RunRole::Train;
    plan.keepLink = true; // runs in a row on one connection
    return plan;
}

koopman::Matrix SerialPanel::previewExcitation() const {
    const auto samples =
        static_cast<koopman::Index>(std::max(1.0, std::round(duration_->value() / samplePeriod_)));
    if (lo_->value() > hi_->value())
        return {};
    const koopman::Excitation e(inputs_, lo_->value(), hi_->value(), transition_->value(),
                                static_cast<std::uint64_t>(seed_->value()));
    return e.sample(samples, samplePeriod_);
}

void SerialPanel::updatePreview() {
    const koopman::Matrix u = previewExcitation();
    ensureSerialGraphs(preview_, inputs_);
    for (int c = 0; c < inputs_; ++c) {
        QVector<double> t, v;
        for (koopman::Index k = 0; k < u.rows() && c < u.cols(); ++k) {
            t.push_back(static_cast<double>(k) * samplePeriod_);
            v.push_back(u(k, c));
        }
        preview_->graph(c)->setData(t, v, true);
    }
    preview_->rescaleAxes();
    preview_->replot();
    live_->showPlan(u, samplePeriod_, !recording_);
}

void SerialPanel::checkTarget() {
    const QString folder = session_->text().trimmed();
    sessionRuns_.clear();
    QString why;
    bool misfit = false;
    if (folder.isEmpty()) {
        why = tr("Choose a session folder to record into.");
    } else if (identified_) {
        try {
            for (const std::string& r : koopman::checkRecordingTarget(
                     folder.toStdString(), kw::serial::recordingSourceOf(rig_)))
                sessionRuns_ << QString::fromStdString(r);
        } catch (const std::exception& e) {
            misfit = true;
            why = tr("This session does not fit the rig: press New session to record into a "
                     "folder made from the rig. %1.")
                      .arg(reasonWithoutPlace(QString::fromUtf8(e.what())));
        }
    }
    // The Control page records into its own session: the Excitation page's problems are not
    // its own.
    const bool onControl = identified_ && pages_->currentWidget() == control_;
    newSession_->setVisible(misfit && !onControl);
    if (why.isEmpty() && !recording_) {
        // Propose the next free name: rec-01 taken → rec-02, and so on.
        const QString proposed = nextFreeRunName(run_->text().trimmed(), sessionRuns_, folder);
        if (proposed != run_->text())
            run_->setText(proposed);
        try {
            koopman::checkRecordingRunName(run_->text().toStdString());
        } catch (const std::exception& e) {
            why = tr("Run name: %1").arg(QString::fromUtf8(e.what()));
        }
    }
    blocker_ = why;
    if (!identified_ && why.isEmpty())
        blockerLabel_->setFullText(tr("Connect a rig to record."));
    else if (onControl)
        blockerLabel_->setFullText(tr("On this page, Start control runs the loop; Start above "
                                      "records on the Excitation page."));
    else if (why.isEmpty())
        blockerLabel_->setFullText(tr("Start records %1: %2 samples (%3 s) into %4.")
                                       .arg(run_->text())
                                       .arg(previewExcitation().rows())
                                       .arg(duration_->value())
                                       .arg(folder));
    else
        blockerLabel_->setFullText(why);
    blockerLabel_->setStyleSheet(
        why.isEmpty() || onControl ? QString() : QStringLiteral("QLabel { color: #a04000; }"));
    updateButtons();
}

void SerialPanel::useNewSessionFolder() {
    const QString fallback =
        QDir(QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation))
            .filePath(QStringLiteral("Koopman Workbench"));
    const auto source = kw::serial::recordingSourceOf(rig_);
    const QString folder = proposeRecordingFolder(
        session_->text().trimmed(), QString::fromStdString(rig_.identity.name), fallback,
        [&source](const QString& candidate) {
            try {
                (void)koopman::checkRecordingTarget(candidate.toStdString(), source);
                return true;
            } catch (const std::exception&) {
                return false;
            }
        });
    emit message(tr("serial: recording into %1 (the open session is not the rig's)").arg(folder));
    setSessionFolder(folder);
}

void SerialPanel::showStatus(const QString& text, bool alarm) {
    status_->setText(text);
    status_->setToolTip(text);
    status_->setStyleSheet(alarm ? QStringLiteral("QLabel { background: #b00020; color: white; "
                                                  "font-weight: bold; padding: 2px 6px; }")
                                 : QString());
}

void SerialPanel::toggleConnection() {
    if (recorder_) { // Disconnect: leaves the rig safe, keeps a run in progress as incomplete
        userDisconnect_ = true;
        QMetaObject::invokeMethod(
            recorder_, [r = recorder_] { r->abort(QStringLiteral("disconnected by the user")); });
        return;
    }
    const QString path = portPath();
    if (path.isEmpty()) {
        showStatus(tr("Choose a serial port first."));
        return;
    }
    if (path.startsWith(kVirtualPrefix)) {
        kw::serial::VirtualRigOptions options;
        options.rig = path.mid(kVirtualPrefix.size()).toStdString();
        try {
            virtualRig_ = std::make_unique<kw::serial::VirtualRigThread>(options);
        } catch (const std::exception& e) {
            showStatus(tr("Could not start the virtual rig: %1").arg(QString::fromUtf8(e.what())));
            return;
        }
        emit message(tr("serial: virtual rig %1 serving on %2")
                         .arg(virtualRig_->name(), virtualRig_->devicePath()));
        connectTo(virtualRig_->devicePath());
        return;
    }
    connectTo(path);
}

void SerialPanel::connectTo(const QString& path) {
    connectedPath_ = path;
    userDisconnect_ = false;
    recorder_ = recorderThread_.launch(
        currentPlan(),
        std::make_unique<kw::serial::SerialPortTransport>(path, baud_->currentData().toInt()));
    connect(recorder_, &kw::serial::Recorder::identified, this, &SerialPanel::onIdentified);
    connect(recorder_, &kw::serial::Recorder::ready, this, &SerialPanel::onReady);
    connect(recorder_, &kw::serial::Recorder::sampleRecorded, this, &SerialPanel::onSample);
    overlay_->listenTo(recorder_);
    connect(recorder_, &kw::serial::Recorder::progress, this, &SerialPanel::onProgress);
    connect(recorder_, &kw::serial::Recorder::runFinished, this, &SerialPanel::onRunFinished);
    connect(recorder_, &kw::serial::Recorder::safeReported, this, &SerialPanel::onSafeReported);
    connect(recorder_, &kw::serial::Recorder::finished, this,
            [this](bool, const QString& reason) { onLinkClosed(reason); });
    connect(recorder_, &kw::serial::Recorder::stalled, this, [this](double silent) {
        emit message(tr("serial: stall, no sample for %1 s").arg(silent, 0, 'f', 2));
    });
    connect(recorder_, &kw::serial::Recorder::rigReported, this,
            [this](int code, const QString& text) {
                emit message(tr("serial: rig says E %1 %2").arg(code).arg(text));
            });
    showStatus(tr("Connecting to %1 …").arg(path));
    QMetaObject::invokeMethod(recorder_, &kw::serial::Recorder::connectRig, Qt::QueuedConnection);
    updateButtons();
}

void SerialPanel::dropRecorder() {
    if (!recorder_)
        return;
    recorder_->disconnect(this);
    recorderThread_.release(QStringLiteral("closed")); // destroyed on its own thread
    recorder_ = nullptr;
    identified_ = ready_ = recording_ = false;
}

void SerialPanel::onIdentified() {
    // Set before identified() and never changed after: safe to copy from this thread.
    rig_ = recorder_->rig();
    identified_ = true;
    identity_->setText(describeRig(rig_));
    identity_->setToolTip(
        tr("The rig's identity line: %1").arg(QString::fromStdString(rig_.rigLine)));
    inputs_ = static_cast<int>(rig_.inputs.size());
    samplePeriod_ = rig_.identity.samplePeriod;
    if (!rig_.inputs.empty()) { // the default range: the first input's MIN…MAX
        const QSignalBlocker blockLo(lo_), blockHi(hi_);
        lo_->setValue(rig_.inputs.front().min);
        hi_->setValue(rig_.inputs.front().max);
    }
    preview_->yAxis->setLabel(unitLabel(tr("duty"), rig_.inputs));
    live_->setChannels(rig_);
    overlay_->setRig(rig_);
    control_->setRig(rig_, connectedPath_, recorder_); // connected after the panel's slots
    QSettings().setValue(kPortKey, portPath());        // remembered: next time it is preselected
    updatePreview();
    showStatus(tr("Connected to %1.").arg(connectedPath_));
    emit message(tr("serial: connected to %1 on %2")
                     .arg(QString::fromStdString(rig_.identity.name), connectedPath_));
    emit connectionChanged(true);
    pages_->setCurrentIndex(pages_->indexOf(preview_->parentWidget())); // next: the run's setup
    checkTarget();
}

void SerialPanel::onReady() {
    ready_ = true;
    updateButtons();
}

void SerialPanel::startRecording(const kw::serial::RecordingPlan& plan) {
    checkTarget(); // the blocker is the Excitation page's; the Control tab checks its own
    if (!recorder_ || !ready_ || recording_ || (!plan.inputs && !blocker_.isEmpty()))
        return;
    live_->startRun();
    overlay_->startRun();
    running_ = plan;
    QMetaObject::invokeMethod(recorder_, [r = recorder_, plan] {
        r->setPlan(plan);
        r->start();
    });
    recording_ = true;
    ready_ = false;
    elapsed_.start();
    replotTimer_.start();
    pages_->setCurrentIndex(pages_->indexOf(plan.inputs ? control_ : live_->parentWidget()));
    showStatus(tr("Recording %1 …").arg(QString::fromStdString(plan.run)));
    onProgress(0, 0, 0, 0, static_cast<qulonglong>(std::llround(plan.duration / samplePeriod_)));
    updateButtons();
}

void SerialPanel::stopRecording() {
    if (recorder_)
        QMetaObject::invokeMethod(recorder_, &kw::serial::Recorder::stop, Qt::QueuedConnection);
}

// The red line is short enough for its two lines at a laptop's dock width; the details (the
// port, the run ended) go to its tooltip and the log.
void SerialPanel::emergencyStop() {
    const QString at = QTime::currentTime().toString(QStringLiteral("HH:mm:ss"));
    if (!recorder_) {
        showStatus(tr("EMERGENCY STOP %1: no rig connected, nothing sent — make the rig safe by "
                      "hand.")
                       .arg(at),
                   true);
        emit message(tr("serial: EMERGENCY STOP — no rig connected, nothing sent"));
        return;
    }
    QMetaObject::invokeMethod(recorder_, &kw::serial::Recorder::emergencyStop,
                              Qt::QueuedConnection);
    const QString run =
        recording_ ? tr("; run %1 ended incomplete (kept)").arg(running_.run.c_str()) : QString();
    showStatus(tr("EMERGENCY STOP %1: SAFE sent — waiting for the rig to answer …").arg(at), true);
    status_->setToolTip(tr("SAFE sent to %1 at %2%3").arg(connectedPath_, at, run));
    emit message(tr("serial: EMERGENCY STOP — SAFE sent to %1%2").arg(connectedPath_, run));
}

void SerialPanel::onSafeReported(bool acknowledged) {
    const QString head = status_->text().section(QStringLiteral(" — "), 0, 0);
    const QString details = status_->toolTip();
    if (acknowledged) {
        showStatus(tr("%1 — rig acknowledged (STOPPED): it is safe.").arg(head), true);
        emit message(tr("serial: the rig acknowledged SAFE (STOPPED)"));
    } else {
        showStatus(tr("%1 — NO answer from the rig within 1 s: make it safe by hand!").arg(head),
                   true);
        emit message(tr("serial: the rig did not acknowledge SAFE within 1 s"));
    }
    status_->setToolTip(details);
}

void SerialPanel::onSample(qulonglong, double t, const QVector<double>& duties,
                           const QVector<double>& pressures, const QVector<double>& outputs) {
    live_->addSample(t, duties, pressures, outputs);
}

void SerialPanel::replotLive() {
    live_->replot(std::max(duration_->value(), samplePeriod_));
}

void SerialPanel::onProgress(qulonglong received, qulonglong dropped, qulonglong duplicates,
                             qulonglong malformed, qulonglong planned) {
    const double remaining =
        static_cast<double>(planned - std::min(planned, received)) * samplePeriod_;
    counters_->setFullText(tr("%1: %2 / %3 samples · dropped %4 · duplicates %5 · malformed %6 · "
                              "%7 s elapsed · %8 s left")
                               .arg(QString::fromStdString(running_.run))
                               .arg(received)
                               .arg(planned)
                               .arg(dropped)
                               .arg(duplicates)
                               .arg(malformed)
                               .arg(elapsed_.elapsed() / 1000.0, 0, 'f', 1)
                               .arg(remaining, 0, 'f', 1));
}

void SerialPanel::onRunFinished(const kw::serial::RecordingOutcome& outcome) {
    recording_ = false;
    replotTimer_.stop();
    replotLive();
    const QString run = QString::fromStdString(outcome.run);
    const QString reason = QString::fromStdString(outcome.reason);
    if (outcome.runCreated)
        counters_->setFullText(tr("%1: %2 of %3 samples on disk · dropped %4 · duplicates %5 · "
                                  "malformed %6")
                                   .arg(run)
                                   .arg(outcome.onDisk)
                                   .arg(outcome.plannedSamples)
                                   .arg(outcome.counts.dropped)
                                   .arg(outcome.counts.duplicates)
                                   .arg(outcome.counts.malformed));
    // An emergency stop keeps its red line; anything else says how the run ended.
    if (!status_->text().startsWith(tr("EMERGENCY STOP")))
        showStatus(outcome.complete
                       ? tr("Run %1 recorded, complete: %2 samples.").arg(run).arg(outcome.onDisk)
                   : outcome.runCreated ? tr("Run %1 ended incomplete (kept): %2").arg(run, reason)
                                        : tr("Run %1 not recorded: %2").arg(run, reason));
    emit message(tr("serial: %1: %2").arg(run, reason));
    // The next run is another excitation (the same seed would repeat this one exactly).
    if (!running_.inputs && outcome.complete && seed_->value() < seed_->maximum())
        seed_->setValue(seed_->value() + 1);
    if (outcome.runCreated)
        emit runRecorded(QString::fromStdString(running_.session.string()), run, outcome.complete);
    checkTarget(); // the run is in the session now: the next free name
}

void SerialPanel::onLinkClosed(const QString& reason) {
    const bool wasConnected = identified_;
    replotTimer_.stop();
    if (!userDisconnect_ && !status_->text().startsWith(tr("EMERGENCY STOP")))
        showStatus(tr("Disconnected from %1: %2").arg(connectedPath_, reason));
    else if (userDisconnect_)
        showStatus(tr("Disconnected from %1.").arg(connectedPath_));
    emit message(tr("serial: link to %1 closed: %2").arg(connectedPath_, reason));
    identity_->setText(tr("not connected"));
    identity_->setToolTip(QString());
    dropRecorder();
    virtualRig_.reset();
    if (wasConnected)
        emit connectionChanged(false);
    checkTarget();
}

void SerialPanel::updateButtons() {
    connect_->setText(recorder_ ? tr("Disconnect") : tr("Connect"));
    port_->setEnabled(!recorder_);
    baud_->setEnabled(!recorder_);
    refresh_->setEnabled(!recorder_);
    // On the Control page the page's own Start runs; this one would record an excitation.
    start_->setEnabled(ready_ && !recording_ && blocker_.isEmpty() &&
                       pages_->currentWidget() != control_);
    start_->setToolTip(blocker_);
    stop_->setEnabled(recording_);
    emergency_->setEnabled(true); // always
    control_->setPanelState(ready_ && !recording_, recording_);
    for (QWidget* w : std::initializer_list<QWidget*>{session_, run_, duration_, transition_, lo_,
                                                      hi_, seed_, role_})
        w->setEnabled(!recording_);
}

} // namespace kw
