// SerialPanel's widgets: the fixed rows at the top and its pages (Rig, Excitation, Control,
// Live). Kept apart from SerialPanel.cpp, which holds what the panel does with them.
#include "gui/serial/SerialPanel.h"

#include "gui/panels/ElidedLabel.h"
#include "gui/plots/PlotStyle.h"
#include "gui/serial/ControlTab.h"
#include "gui/serial/LiveRunPlots.h"
#include "gui/serial/ModelChooser.h"
#include "gui/serial/ModelOverlay.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFont>
#include <QFontMetrics>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QShortcut>
#include <QSpinBox>
#include <QTabWidget>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <algorithm>
#include <climits>

namespace kw {

void SerialPanel::buildUi() {
    // Top: the buttons and three fixed-height lines that never move; below: the pages (the
    // rig, the run's excitation, the live plots), so the whole panel fits a laptop's dock.
    auto* layout = new QVBoxLayout(this);
    layout->setSpacing(3);
    layout->setContentsMargins(4, 4, 4, 4);

    // Rows that never change: Start and Stop the same size in the same place.
    auto* buttons = new QHBoxLayout;
    start_ = new QPushButton(tr("Start"), this);
    start_->setObjectName(QStringLiteral("serialStart"));
    stop_ = new QPushButton(tr("Stop"), this);
    stop_->setObjectName(QStringLiteral("serialStop"));
    const int width = std::max(start_->sizeHint().width(), stop_->sizeHint().width()) + 8;
    for (QPushButton* b : {start_, stop_})
        b->setFixedWidth(width);
    emergency_ = new QPushButton(tr("EMERGENCY STOP (Esc)"), this);
    emergency_->setObjectName(QStringLiteral("emergencyStop"));
    emergency_->setToolTip(tr("Send SAFE to the rig now: valves closed, chambers vented"));
    emergency_->setStyleSheet(QStringLiteral(
        "QPushButton { background: #c0392b; color: white; font-weight: bold; padding: 4px; }"));
    // Its text is drawn bold (the style sheet), so it is measured bold: measured in the
    // normal font it was cut to ":MERGENCY STOP (Esc" in the 350-pixel dock of a laptop.
    QFont bold = emergency_->font();
    bold.setBold(true);
    emergency_->setMinimumWidth(QFontMetrics(bold).horizontalAdvance(emergency_->text()) + 24);
    // The emergency stop has the full width of its own row above Start and Stop: beside
    // them it made the panel wider than the Serial dock at 1366 pixels.
    layout->addWidget(emergency_);
    // Shown only when the session is not the rig's: one click to a folder made from the rig.
    newSession_ = new QPushButton(tr("New session"), this);
    newSession_->setObjectName(QStringLiteral("serialNewSession"));
    newSession_->setToolTip(tr("Record into a new session folder beside this one, made from "
                               "the rig's channels on the first run"));
    newSession_->setVisible(false);
    buttons->addWidget(start_);
    buttons->addWidget(stop_);
    buttons->addStretch(1);
    buttons->addWidget(newSession_);
    layout->addLayout(buttons);

    const int line = fontMetrics().lineSpacing();
    // Two lines whatever the reason's length: the cure comes first, the details may end in
    // "…" (all of it in the tooltip).
    blockerLabel_ = new ElidedLabel(2, this);
    blockerLabel_->setObjectName(QStringLiteral("serialStartBlocker"));
    counters_ = new ElidedLabel(1, this);
    counters_->setObjectName(QStringLiteral("serialCounters"));
    status_ = new QLabel(this);
    status_->setObjectName(QStringLiteral("serialStatus"));
    status_->setWordWrap(true);
    status_->setAlignment(Qt::AlignVCenter | Qt::AlignLeft);
    status_->setFixedHeight(line * 2 + 6);
    status_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
    layout->addWidget(blockerLabel_);
    layout->addWidget(counters_);
    layout->addWidget(status_);

    pages_ = new QTabWidget(this);
    pages_->setObjectName(QStringLiteral("serialPages"));
    pages_->setDocumentMode(true);
    layout->addWidget(pages_, 1);

    pages_->addTab(buildRigPage(pages_), tr("Rig"));
    ModelChooser* chooser = nullptr;
    pages_->addTab(buildExcitationPage(pages_, &chooser), tr("Excitation"));

    // The Live page: the overlay's running NRMSE, one line, above the plots.
    auto* livePage = new QWidget(pages_);
    auto* liveLayout = new QVBoxLayout(livePage);
    liveLayout->setContentsMargins(2, 2, 2, 0);
    liveLayout->setSpacing(0);
    auto* scores = new ElidedLabel(1, livePage);
    live_ = new LiveRunPlots(livePage);
    liveLayout->addWidget(scores);
    liveLayout->addWidget(live_, 1);
    pages_->addTab(livePage, tr("Live"));
    overlay_ = new ModelOverlay(chooser, live_, scores, this);
    pages_->insertTab(pages_->indexOf(livePage), control_ = new ControlTab(pages_), tr("Control"));

    // Esc reaches the emergency stop from anywhere in the window.
    auto* esc = new QShortcut(QKeySequence(Qt::Key_Escape), this);
    esc->setContext(Qt::WindowShortcut);
    connect(esc, &QShortcut::activated, this, &SerialPanel::emergencyStop);
    connect(emergency_, &QPushButton::clicked, this, &SerialPanel::emergencyStop);
    connect(refresh_, &QPushButton::clicked, this, &SerialPanel::refreshPorts);
    connect(connect_, &QPushButton::clicked, this, &SerialPanel::toggleConnection);
    connect(start_, &QPushButton::clicked, this, [this] { startRecording(currentPlan()); });
    connect(control_, &ControlTab::startRequested, this, &SerialPanel::startRecording);
    connect(control_, &ControlTab::stopRequested, this, &SerialPanel::stopRecording);
    connect(control_, &ControlTab::message, this, &SerialPanel::message);
    connect(stop_, &QPushButton::clicked, this, &SerialPanel::stopRecording);
    connect(pages_, &QTabWidget::currentChanged, this, &SerialPanel::checkTarget);
    connect(newSession_, &QPushButton::clicked, this, &SerialPanel::useNewSessionFolder);
    connect(session_, &QLineEdit::textChanged, this, &SerialPanel::checkTarget);
    connect(run_, &QLineEdit::textEdited, this, &SerialPanel::checkTarget);
    for (QDoubleSpinBox* s : {duration_, transition_, lo_, hi_})
        connect(s, &QDoubleSpinBox::valueChanged, this, &SerialPanel::updatePreview);
    connect(seed_, &QSpinBox::valueChanged, this, &SerialPanel::updatePreview);
    connect(duration_, &QDoubleSpinBox::valueChanged, this, &SerialPanel::checkTarget);
}


QWidget* SerialPanel::buildRigPage(QWidget* parent) {
    auto* link = new QWidget(parent);
    auto* linkGrid = new QGridLayout(link);
    linkGrid->setContentsMargins(2, 4, 2, 2);
    port_ = new QComboBox(link);
    port_->setEditable(true); // a path not listed (a pty made by other means) is typed in
    port_->setObjectName(QStringLiteral("serialPort"));
    port_->setInsertPolicy(QComboBox::NoInsert);
    port_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    port_->setMinimumContentsLength(12);
    port_->setToolTip(tr("A serial port, the pseudo-terminal of a running virtual rig "
                         "(koopman-cli rig --pty), or a virtual rig started here"));
    refresh_ = new QPushButton(tr("Refresh"), link);
    baud_ = new QComboBox(link);
    for (int b : {9600, 57600, 115200, 230400, 250000, 500000, 1000000})
        baud_->addItem(QString::number(b), b);
    baud_->setCurrentText(QStringLiteral("115200"));
    connect_ = new QPushButton(tr("Disconnect"), link); // the wider text sizes the button
    connect_->setMinimumWidth(connect_->sizeHint().width());
    connect_->setObjectName(QStringLiteral("serialConnect"));
    linkGrid->addWidget(new QLabel(tr("Port"), link), 0, 0);
    linkGrid->addWidget(port_, 0, 1, 1, 3);
    linkGrid->addWidget(refresh_, 0, 4);
    linkGrid->addWidget(new QLabel(tr("Baud"), link), 1, 0);
    linkGrid->addWidget(baud_, 1, 1);
    linkGrid->addWidget(connect_, 1, 3, 1, 2);
    linkGrid->setColumnStretch(2, 1);
    identity_ = new QLabel(tr("not connected"), link);
    identity_->setObjectName(QStringLiteral("rigIdentity"));
    identity_->setWordWrap(true);
    identity_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    identity_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    identity_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    linkGrid->addWidget(identity_, 2, 0, 1, 5);
    linkGrid->setRowStretch(2, 1);
    return link;
}

QWidget* SerialPanel::buildExcitationPage(QWidget* parent, ModelChooser** chooser) {
    auto* excitation = new QWidget(parent);
    excitation->setToolTip(tr("The rig is driven with random levels between the lowest and "
                              "highest level, changing smoothly over the transition time T; "
                              "the seed makes a run repeatable."));
    auto* grid = new QGridLayout(excitation);
    grid->setContentsMargins(2, 4, 2, 2);
    grid->setVerticalSpacing(2);
    session_ = new QLineEdit(excitation);
    session_->setObjectName(QStringLiteral("serialSession"));
    session_->setPlaceholderText(tr("session folder (created from the rig if new)"));
    auto* browse = new QPushButton(tr("…"), excitation);
    browse->setToolTip(tr("Choose the session folder"));
    browse->setFixedWidth(browse->fontMetrics().horizontalAdvance(QStringLiteral("……")) + 16);
    run_ = new QLineEdit(QStringLiteral("rec-01"), excitation);
    run_->setObjectName(QStringLiteral("serialRun"));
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
    seed_ = new QSpinBox(excitation);
    seed_->setObjectName(QStringLiteral("serialSeed"));
    seed_->setToolTip(tr("Moves on by one after each complete run, so that runs in a row are "
                         "different excitations"));
    seed_->setRange(0, INT_MAX);
    role_ = new QComboBox(excitation);
    role_->addItem(tr("train"));
    role_->addItem(tr("test"));
    // Two label–field pairs per row: columns 0/1 and 2/3.
    const auto field = [excitation, grid](int row, int pair, const QString& text, QWidget* w) {
        grid->addWidget(new QLabel(text, excitation), row, 2 * pair);
        grid->addWidget(w, row, 2 * pair + 1);
    };
    auto* sessionRow = new QHBoxLayout;
    sessionRow->addWidget(session_, 1);
    sessionRow->addWidget(browse);
    grid->addWidget(new QLabel(tr("Session"), excitation), 0, 0);
    grid->addLayout(sessionRow, 0, 1, 1, 3);
    field(1, 0, tr("Run"), run_);
    field(1, 1, tr("Role"), role_);
    field(2, 0, tr("Duration"), duration_);
    field(2, 1, tr("T"), transition_);
    field(3, 0, tr("Lowest"), lo_);
    field(3, 1, tr("Highest"), hi_);
    field(4, 0, tr("Seed"), seed_);
    transition_->setToolTip(tr("Transition time T: how long the excitation takes to move "
                               "from one level to the next"));
    grid->setColumnStretch(1, 1);
    grid->setColumnStretch(3, 1);
    *chooser = new ModelChooser(excitation); // the model drawn over the live outputs
    grid->addWidget(*chooser, 5, 0, 1, 4);
    preview_ = makeSerialPlot(tr("planned duty"), excitation);
    preview_->setObjectName(QStringLiteral("excitationPreview"));
    grid->addWidget(preview_, 6, 0, 1, 4);
    grid->setRowStretch(6, 1);
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString dir = QFileDialog::getExistingDirectory(this, tr("Session folder"));
        if (!dir.isEmpty())
            session_->setText(dir);
    });
    return excitation;
}

} // namespace kw
