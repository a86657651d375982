#include "gui/serial/SerialPanel.h"

#include "gui/plots/PlotStyle.h"
#include "koopman/rigs/Excitation.h"
#include "serial/SerialPortTransport.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSerialPortInfo>
#include <QShortcut>
#include <QSpinBox>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <climits>
#include <cmath>

namespace kw {

namespace {

QCustomPlot* makePlot(const QString& yLabel, QWidget* parent) {
    auto* plot = new QCustomPlot(parent);
    plot->setMinimumHeight(110);
    plot->xAxis->setLabel(QObject::tr("t (s)"));
    plot->yAxis->setLabel(yLabel);
    return plot;
}

void ensureGraphs(QCustomPlot* plot, int count) {
    while (plot->graphCount() < count) {
        QCPGraph* g = plot->addGraph();
        g->setPen(QPen(seriesColor(plot->graphCount() - 1), 1.5));
    }
}

} // namespace

SerialPanel::SerialPanel(QWidget* parent) : QWidget(parent) {
    buildUi();
    refreshPorts();
    replotTimer_.setInterval(100); // live plots redraw at most 10 times a second
    connect(&replotTimer_, &QTimer::timeout, this, &SerialPanel::replotLive);
    updatePreview();
    updateButtons();
}

// recorderThread_ aborts a run in progress ("closed": SAFE sent, the run kept incomplete) and
// joins its thread; the panel only stops listening first.
SerialPanel::~SerialPanel() {
    dropRecorder();
}

void SerialPanel::buildUi() {
    auto* layout = new QVBoxLayout(this);

    auto* link = new QGroupBox(tr("Rig"), this);
    auto* linkForm = new QFormLayout(link);
    auto* portRow = new QHBoxLayout;
    port_ = new QComboBox(link);
    port_->setEditable(true); // a pty path (koopman-cli rig) is typed in
    port_->setObjectName(QStringLiteral("serialPort"));
    refresh_ = new QPushButton(tr("Refresh"), link);
    portRow->addWidget(port_, 1);
    portRow->addWidget(refresh_);
    linkForm->addRow(tr("Port"), portRow);
    baud_ = new QComboBox(link);
    for (int b : {9600, 57600, 115200, 230400, 250000, 500000, 1000000})
        baud_->addItem(QString::number(b), b);
    baud_->setCurrentText(QStringLiteral("115200"));
    linkForm->addRow(tr("Baud"), baud_);
    connect_ = new QPushButton(tr("Connect"), link);
    connect_->setObjectName(QStringLiteral("serialConnect"));
    linkForm->addRow(connect_);
    identity_ = new QLabel(tr("not connected"), link);
    identity_->setWordWrap(true);
    identity_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    linkForm->addRow(tr("Identity"), identity_);
    layout->addWidget(link);

    auto* excitation = new QGroupBox(tr("Excitation (METHOD.md §9)"), this);
    auto* form = new QFormLayout(excitation);
    auto* sessionRow = new QHBoxLayout;
    session_ = new QLineEdit(excitation);
    session_->setPlaceholderText(tr("session folder (created from the rig if new)"));
    auto* browse = new QPushButton(tr("…"), excitation);
    sessionRow->addWidget(session_, 1);
    sessionRow->addWidget(browse);
    form->addRow(tr("Session"), sessionRow);
    run_ = new QLineEdit(QStringLiteral("rec-01"), excitation);
    form->addRow(tr("Run"), run_);
    const auto spin = [excitation](double lo, double hi, double value, int decimals,
                                   const QString& suffix) {
        auto* s = new QDoubleSpinBox(excitation);
        s->setRange(lo, hi);
        s->setDecimals(decimals);
        s->setValue(value);
        s->setSuffix(suffix);
        return s;
    };
    duration_ = spin(0.1, 1e6, 60.0, 1, tr(" s"));
    duration_->setObjectName(QStringLiteral("serialDuration"));
    transition_ = spin(0.01, 1e4, 3.0, 2, tr(" s"));
    lo_ = spin(-1e6, 1e6, 51.2, 2, QString());
    hi_ = spin(-1e6, 1e6, 153.6, 2, QString());
    form->addRow(tr("Duration"), duration_);
    form->addRow(tr("Transition T"), transition_);
    form->addRow(tr("Lowest level"), lo_);
    form->addRow(tr("Highest level"), hi_);
    seed_ = new QSpinBox(excitation);
    seed_->setRange(0, INT_MAX);
    form->addRow(tr("Seed"), seed_);
    role_ = new QComboBox(excitation);
    role_->addItem(tr("train"));
    role_->addItem(tr("test"));
    form->addRow(tr("Role"), role_);
    preview_ = makePlot(tr("duty"), excitation);
    preview_->setObjectName(QStringLiteral("excitationPreview"));
    form->addRow(preview_);
    layout->addWidget(excitation);

    auto* buttons = new QHBoxLayout;
    start_ = new QPushButton(tr("Start"), this);
    stop_ = new QPushButton(tr("Stop"), this);
    emergency_ = new QPushButton(tr("EMERGENCY STOP (Esc)"), this);
    emergency_->setObjectName(QStringLiteral("emergencyStop"));
    emergency_->setStyleSheet(QStringLiteral(
        "QPushButton { background: #c0392b; color: white; font-weight: bold; padding: 6px; }"));
    buttons->addWidget(start_);
    buttons->addWidget(stop_);
    buttons->addWidget(emergency_, 1);
    layout->addLayout(buttons);

    counters_ = new QLabel(this);
    status_ = new QLabel(this);
    status_->setWordWrap(true);
    layout->addWidget(counters_);
    layout->addWidget(status_);
    inputsPlot_ = makePlot(tr("duty"), this);
    pressuresPlot_ = makePlot(tr("pressure"), this);
    outputsPlot_ = makePlot(tr("output"), this);
    layout->addWidget(inputsPlot_, 1);
    layout->addWidget(pressuresPlot_, 1);
    layout->addWidget(outputsPlot_, 1);

    // Esc reaches the emergency stop from anywhere in the window.
    auto* esc = new QShortcut(QKeySequence(Qt::Key_Escape), this);
    esc->setContext(Qt::WindowShortcut);
    connect(esc, &QShortcut::activated, this, &SerialPanel::emergencyStop);
    connect(emergency_, &QPushButton::clicked, this, &SerialPanel::emergencyStop);
    connect(refresh_, &QPushButton::clicked, this, &SerialPanel::refreshPorts);
    connect(connect_, &QPushButton::clicked, this, &SerialPanel::toggleConnection);
    connect(start_, &QPushButton::clicked, this, &SerialPanel::startRecording);
    connect(stop_, &QPushButton::clicked, this, &SerialPanel::stopRecording);
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, tr("Session folder"));
        if (!dir.isEmpty())
            session_->setText(dir);
    });
    for (QDoubleSpinBox* s : {duration_, transition_, lo_, hi_})
        connect(s, &QDoubleSpinBox::valueChanged, this, &SerialPanel::updatePreview);
    connect(seed_, &QSpinBox::valueChanged, this, &SerialPanel::updatePreview);
}

void SerialPanel::setSessionFolder(const QString& folder) {
    session_->setText(folder);
}

void SerialPanel::refreshPorts() {
    const QString current = port_->currentText();
    port_->clear();
    for (const QSerialPortInfo& info : QSerialPortInfo::availablePorts())
        port_->addItem(info.systemLocation(), info.description());
    if (!current.isEmpty())
        port_->setCurrentText(current);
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
    ensureGraphs(preview_, static_cast<int>(u.cols()));
    for (int c = 0; c < preview_->graphCount(); ++c) {
        QVector<double> t, v;
        for (koopman::Index k = 0; k < u.rows() && c < u.cols(); ++k) {
            t.push_back(static_cast<double>(k) * samplePeriod_);
            v.push_back(u(k, c));
        }
        preview_->graph(c)->setData(t, v, true);
    }
    preview_->rescaleAxes();
    preview_->replot();
}

void SerialPanel::makeRecorder() {
    recorder_ = recorderThread_.launch(currentPlan(),
                                       std::make_unique<kw::serial::SerialPortTransport>(
                                           port_->currentText(), baud_->currentData().toInt()));
    connect(recorder_, &kw::serial::Recorder::identified, this, &SerialPanel::onIdentified);
    connect(recorder_, &kw::serial::Recorder::sampleRecorded, this, &SerialPanel::onSample);
    connect(recorder_, &kw::serial::Recorder::progress, this, &SerialPanel::onProgress);
    connect(recorder_, &kw::serial::Recorder::finished, this, &SerialPanel::onFinished);
    connect(recorder_, &kw::serial::Recorder::stalled, this, [this](double silent) {
        emit message(tr("serial: stall, no sample for %1 s").arg(silent, 0, 'f', 2));
    });
    connect(recorder_, &kw::serial::Recorder::rigReported, this,
            [this](int code, const QString& text) {
                emit message(tr("serial: rig says E %1 %2").arg(code).arg(text));
            });
}

void SerialPanel::dropRecorder() {
    if (!recorder_)
        return;
    recorder_->disconnect(this);
    recorderThread_.release(QStringLiteral("closed")); // destroyed on its own thread
    recorder_ = nullptr;
    ready_ = recording_ = false;
}

void SerialPanel::toggleConnection() {
    if (recorder_) { // Disconnect: leaves the rig safe, keeps a run in progress as incomplete
        QMetaObject::invokeMethod(
            recorder_, [r = recorder_] { r->abort(QStringLiteral("disconnected by the user")); });
        return;
    }
    if (port_->currentText().isEmpty()) {
        status_->setText(tr("Choose a serial port first."));
        return;
    }
    makeRecorder();
    status_->setText(tr("Connecting to %1 …").arg(port_->currentText()));
    QMetaObject::invokeMethod(recorder_, &kw::serial::Recorder::connectRig, Qt::QueuedConnection);
    updateButtons();
}

void SerialPanel::onIdentified(const QString& rigLine) {
    ready_ = true;
    identity_->setText(rigLine);
    const koopman::protocol::RigDescription& rig = recorder_->rig();
    inputs_ = static_cast<int>(rig.inputs.size());
    samplePeriod_ = rig.identity.samplePeriod;
    if (!rig.inputs.empty()) { // the default range: the first input's MIN…MAX
        lo_->setValue(rig.inputs.front().min);
        hi_->setValue(rig.inputs.front().max);
    }
    status_->setText(tr("Rig ready."));
    updatePreview();
    updateButtons();
}

void SerialPanel::startRecording() {
    if (!recorder_ || !ready_)
        return;
    if (session_->text().isEmpty() || run_->text().isEmpty()) {
        status_->setText(tr("Choose a session folder and a run name."));
        return;
    }
    for (QCustomPlot* p : {inputsPlot_, pressuresPlot_, outputsPlot_})
        p->clearGraphs();
    const kw::serial::RecordingPlan plan = currentPlan();
    QMetaObject::invokeMethod(recorder_, [r = recorder_, plan] {
        r->setPlan(plan);
        r->start();
    });
    recording_ = true;
    elapsed_.start();
    replotTimer_.start();
    status_->setText(tr("Recording …"));
    updateButtons();
}

void SerialPanel::stopRecording() {
    if (recorder_)
        QMetaObject::invokeMethod(recorder_, &kw::serial::Recorder::stop, Qt::QueuedConnection);
}

void SerialPanel::emergencyStop() {
    if (recorder_)
        QMetaObject::invokeMethod(recorder_,
                                  [r = recorder_] { r->abort(QStringLiteral("emergency stop")); });
    emit message(tr("serial: EMERGENCY STOP — SAFE sent"));
}

void SerialPanel::onSample(qulonglong, double t, const QVector<double>& duties,
                           const QVector<double>& pressures, const QVector<double>& outputs) {
    const auto add = [t](QCustomPlot* plot, const QVector<double>& values) {
        ensureGraphs(plot, static_cast<int>(values.size()));
        for (int i = 0; i < values.size(); ++i)
            plot->graph(i)->addData(t, values[i]);
    };
    add(inputsPlot_, duties);
    add(pressuresPlot_, pressures);
    add(outputsPlot_, outputs);
}

void SerialPanel::replotLive() {
    for (QCustomPlot* p : {inputsPlot_, pressuresPlot_, outputsPlot_}) {
        p->rescaleAxes();
        p->replot(QCustomPlot::rpQueuedReplot);
    }
}

void SerialPanel::onProgress(qulonglong received, qulonglong dropped, qulonglong duplicates,
                             qulonglong malformed, qulonglong planned) {
    planned_ = planned;
    const double remaining =
        static_cast<double>(planned - std::min(planned, received)) * samplePeriod_;
    counters_->setText(tr("received %1 / %2 · dropped %3 · duplicates %4 · malformed %5 · "
                          "elapsed %6 s · remaining %7 s")
                           .arg(received)
                           .arg(planned)
                           .arg(dropped)
                           .arg(duplicates)
                           .arg(malformed)
                           .arg(elapsed_.elapsed() / 1000.0, 0, 'f', 1)
                           .arg(remaining, 0, 'f', 1));
}

void SerialPanel::onFinished(bool complete, const QString& reason) {
    const kw::serial::RecordingOutcome outcome = recorder_->outcome();
    replotTimer_.stop();
    replotLive();
    status_->setText((complete ? tr("Done: %1") : tr("Ended: %1")).arg(reason));
    identity_->setText(tr("not connected"));
    emit message(tr("serial: %1").arg(reason));
    if (outcome.runCreated)
        emit runRecorded(session_->text(), run_->text(), complete);
    dropRecorder();
    updateButtons();
}

void SerialPanel::updateButtons() {
    connect_->setText(recorder_ ? tr("Disconnect") : tr("Connect"));
    port_->setEnabled(!recorder_);
    baud_->setEnabled(!recorder_);
    start_->setEnabled(ready_ && !recording_);
    stop_->setEnabled(recording_);
    emergency_->setEnabled(true); // always
}

} // namespace kw
