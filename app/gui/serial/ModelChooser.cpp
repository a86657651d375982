#include "gui/serial/ModelChooser.h"

#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>

namespace kw {

// No file path starts with U+0001: the fitted entry's data can never be a chosen file.
const QString ModelChooser::kFitted = QStringLiteral("\u0001fitted");

ModelChooser::ModelChooser(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("overlayChooser")); // configure() renames it for other uses
    auto* grid = new QGridLayout(this);
    grid->setContentsMargins(0, 0, 0, 0);
    grid->setVerticalSpacing(1);
    model_ = new QComboBox(this);
    model_->setObjectName(QStringLiteral("overlayModel"));
    model_->addItem(tr("None"), QString());
    model_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    model_->setMinimumContentsLength(6);
    model_->setToolTip(tr("A saved model (MODEL.json) whose one-step and h-step predictions "
                          "are drawn over the live outputs while recording"));
    open_ = new QPushButton(tr("…"), this);
    open_->setFixedWidth(open_->fontMetrics().horizontalAdvance(QStringLiteral("……")) + 16);
    open_->setObjectName(QStringLiteral("overlayOpen"));
    open_->setToolTip(tr("Choose a saved model file"));
    horizon_ = new QSpinBox(this);
    horizon_->setObjectName(QStringLiteral("overlayHorizon"));
    horizon_->setRange(1, 1000);
    horizon_->setValue(10);
    horizon_->setPrefix(tr("h = "));
    horizon_->setToolTip(tr("The h-step prediction starts from the measurements h samples "
                            "earlier and is fed the inputs applied since"));
    problem_ = new QLabel(this);
    problem_->setObjectName(QStringLiteral("overlayProblem"));
    problem_->setWordWrap(true);
    problem_->setStyleSheet(QStringLiteral("QLabel { color: #b00020; }"));
    problem_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
    problem_->setVisible(false);
    grid->addWidget(new QLabel(tr("Model"), this), 0, 0);
    grid->addWidget(model_, 0, 1);
    grid->addWidget(open_, 0, 2);
    grid->addWidget(horizon_, 0, 3);
    grid->addWidget(problem_, 1, 0, 1, 4);
    grid->setColumnStretch(1, 1);

    connect(open_, &QPushButton::clicked, this, &ModelChooser::browse);
    connect(model_, &QComboBox::activated, this, [this] { emit modelChanged(modelFile()); });
    connect(horizon_, &QSpinBox::valueChanged, this, &ModelChooser::horizonChanged);
}

void ModelChooser::browse() {
    const QString path = QFileDialog::getOpenFileName(this, tr("Saved model"), QString(),
                                                      tr("Saved models (*.json);;All files (*)"));
    if (!path.isEmpty())
        chooseFile(path);
}

void ModelChooser::chooseFile(const QString& path) {
    int at = model_->findData(path);
    if (at < 0) {
        model_->addItem(QFileInfo(path).fileName(), path);
        at = model_->count() - 1;
        model_->setItemData(at, path, Qt::ToolTipRole);
    }
    model_->setCurrentIndex(at);
    emit modelChanged(path);
}

void ModelChooser::setFitted(const QString& label) {
    const int at = model_->findData(kFitted);
    const bool chosen = at >= 0 && model_->currentIndex() == at;
    if (label.isEmpty()) {
        if (at >= 0)
            model_->removeItem(at);
        if (chosen)
            chooseNone();
        return;
    }
    if (at >= 0) {
        model_->setItemText(at, label);
    } else {
        model_->insertItem(1, label, kFitted);
        model_->setItemData(1, tr("The fit selected in the Results table"), Qt::ToolTipRole);
    }
    if (chosen)
        emit modelChanged(kFitted); // another fit selected: the overlay takes it
}

void ModelChooser::chooseFitted() {
    const int at = model_->findData(kFitted);
    if (at < 0)
        return;
    model_->setCurrentIndex(at);
    emit modelChanged(kFitted);
}

void ModelChooser::chooseNone() {
    model_->setCurrentIndex(0);
    emit modelChanged(QString());
}

QString ModelChooser::modelFile() const {
    return model_->currentData().toString();
}

int ModelChooser::horizon() const {
    return horizon_->value();
}

void ModelChooser::configure(const QString& prefix, const QString& modelTip,
                             const QString& horizonPrefix, const QString& horizonTip) {
    setObjectName(prefix + QStringLiteral("Chooser"));
    model_->setObjectName(prefix + QStringLiteral("Model"));
    model_->setToolTip(modelTip);
    open_->setObjectName(prefix + QStringLiteral("Open"));
    horizon_->setObjectName(prefix + QStringLiteral("Horizon"));
    horizon_->setPrefix(horizonPrefix);
    horizon_->setToolTip(horizonTip);
    problem_->setObjectName(prefix + QStringLiteral("Problem"));
}

void ModelChooser::setProblem(const QString& text) {
    problem_->setText(text);
    problem_->setToolTip(text);
    problem_->setVisible(!text.isEmpty());
}

} // namespace kw
