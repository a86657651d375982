#include "gui/panels/ModelSetupPanel.h"

#include "gui/panels/ParameterWidgets.h"
#include "koopman/evaluation/MemoryBudget.h"
#include "koopman/schema/FitParameters.h"
#include "registry/PluginRegistry.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

namespace kw {

namespace {

// Parameters every fit has; the panel shows them once, not per plugin.
bool isCommonParameter(const std::string& name) {
    return name == "degree" || name == "delays" || name == "ridge" || name == "rollout";
}

QString dimText(const std::optional<std::uint64_t>& v) {
    if (!v)
        return QStringLiteral("—");
    if (*v == ~std::uint64_t{0})
        return QStringLiteral("overflow");
    // Qt 6's C locale omits group separators unless asked: 4,826,808 reads, 4826808 does not.
    QLocale locale = QLocale::c();
    locale.setNumberOptions(QLocale::DefaultNumberOptions);
    return locale.toString(qulonglong(*v));
}

} // namespace

ModelSetupPanel::ModelSetupPanel(const PluginRegistry& registry, QWidget* parent)
    : QWidget(parent), registry_(registry), basis_(new QComboBox(this)), model_(new QComboBox(this)),
      degree_(new QSpinBox(this)), delays_(new QSpinBox(this)), ridge_(new QDoubleSpinBox(this)),
      rollout_(new QComboBox(this)), extraForm_(new QFormLayout), sweepBases_(new QLineEdit(this)),
      sweepModels_(new QLineEdit(this)), sweepFrom_(new QSpinBox(this)), sweepTo_(new QSpinBox(this)),
      baseline_(new QCheckBox(tr("SSM baseline"), this)) {
    basis_->setObjectName(QStringLiteral("basisCombo"));
    model_->setObjectName(QStringLiteral("modelCombo"));
    degree_->setObjectName(QStringLiteral("degreeSpin"));
    delays_->setObjectName(QStringLiteral("delaysSpin"));
    for (const PluginEntry* e : registry_.entries("basis"))
        basis_->addItem(QString::fromStdString(e->metadata.name), QString::fromStdString(e->metadata.id));
    for (const PluginEntry* e : registry_.entries("model"))
        model_->addItem(QString::fromStdString(e->metadata.name), QString::fromStdString(e->metadata.id));
    degree_->setRange(1, 12);
    degree_->setValue(2);
    delays_->setRange(0, 10);
    delays_->setValue(1);
    ridge_->setRange(0.0, 1e6);
    ridge_->setDecimals(6);
    rollout_->addItems({QStringLiteral("lifted"), QStringLiteral("relifted")});

    auto* form = new QFormLayout;
    form->addRow(tr("Model"), model_);
    form->addRow(tr("Basis"), basis_);
    form->addRow(tr("Degree ρ"), degree_);
    form->addRow(tr("Delays d"), delays_);
    form->addRow(tr("Ridge λ"), ridge_);
    form->addRow(tr("Rollout"), rollout_);
    auto* dims = new QFormLayout;
    for (const auto& [key, title] : {std::pair{"basisDim", tr("Basis dimension N_h")},
                                     std::pair{"liftedDim", tr("Lifted dimension N")},
                                     std::pair{"regressorDim", tr("Regressor columns")},
                                     std::pair{"memory", tr("Memory estimate")},
                                     std::pair{"guard", tr("Guard")}}) {
        auto* label = new QLabel(QStringLiteral("—"), this);
        label->setObjectName(QString::fromLatin1(key) + QStringLiteral("Label"));
        label->setTextInteractionFlags(Qt::TextSelectableByMouse);
        labels_[QString::fromLatin1(key)] = label;
        dims->addRow(title, label);
    }
    auto* fit = new QPushButton(tr("Fit"), this);
    fit->setObjectName(QStringLiteral("fitButton"));
    fit->setToolTip(tr("Fit this model (F5)"));

    sweepBases_->setText(QStringLiteral("monomial,hermite,gaussian,fourier,sparse-fourier"));
    sweepModels_->setText(QStringLiteral("linear,bilinear,nonlinear"));
    sweepFrom_->setRange(1, 12);
    sweepTo_->setRange(1, 12);
    sweepTo_->setValue(2);
    baseline_->setChecked(true);
    auto* sweepForm = new QFormLayout;
    sweepForm->addRow(tr("Bases"), sweepBases_);
    sweepForm->addRow(tr("Models"), sweepModels_);
    auto* range = new QHBoxLayout;
    range->addWidget(sweepFrom_);
    range->addWidget(new QLabel(QStringLiteral("–"), this));
    range->addWidget(sweepTo_);
    sweepForm->addRow(tr("Degrees"), range);
    sweepForm->addRow(QString(), baseline_);
    auto* sweep = new QPushButton(tr("Sweep"), this);
    sweep->setObjectName(QStringLiteral("sweepButton"));
    sweep->setToolTip(tr("Run Algorithm 1 over every combination (F6)"));
    auto* sweepBox = new QGroupBox(tr("Sweep (Algorithm 1)"), this);
    auto* sweepLayout = new QVBoxLayout(sweepBox);
    sweepLayout->addLayout(sweepForm);
    sweepLayout->addWidget(sweep);

    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addLayout(extraForm_);
    layout->addLayout(dims);
    layout->addWidget(fit);
    layout->addWidget(sweepBox);
    layout->addStretch(1);

    connect(fit, &QPushButton::clicked, this, &ModelSetupPanel::fitRequested);
    connect(sweep, &QPushButton::clicked, this, &ModelSetupPanel::sweepRequested);
    connect(model_, &QComboBox::currentIndexChanged, this, [this] { rebuildParameters(); });
    connect(basis_, &QComboBox::currentIndexChanged, this, [this] { rebuildParameters(); });
    connect(degree_, &QSpinBox::valueChanged, this, &ModelSetupPanel::updateEstimate);
    connect(delays_, &QSpinBox::valueChanged, this, &ModelSetupPanel::updateEstimate);
    setModel(QStringLiteral("nonlinear"));
    setBasis(QStringLiteral("monomial"));
    rebuildParameters();
}

void ModelSetupPanel::setSessionShape(int outputs, int inputs, std::uint64_t trainingSamples,
                                      std::uint64_t evaluatedSamples) {
    outputs_ = outputs;
    inputs_ = inputs;
    trainingSamples_ = trainingSamples;
    evaluatedSamples_ = evaluatedSamples;
    updateEstimate();
}

void ModelSetupPanel::setBasis(const QString& id) {
    const int i = basis_->findData(id);
    if (i >= 0)
        basis_->setCurrentIndex(i);
}

void ModelSetupPanel::setModel(const QString& id) {
    const int i = model_->findData(id);
    if (i >= 0)
        model_->setCurrentIndex(i);
}

void ModelSetupPanel::setDegree(int degree) { degree_->setValue(degree); }
void ModelSetupPanel::setDelays(int delays) { delays_->setValue(delays); }
void ModelSetupPanel::setSweepBases(const QStringList& ids) { sweepBases_->setText(ids.join(',')); }
void ModelSetupPanel::setSweepModels(const QStringList& ids) { sweepModels_->setText(ids.join(',')); }
void ModelSetupPanel::setSweepDegrees(int from, int to) {
    sweepFrom_->setValue(from);
    sweepTo_->setValue(to);
}

QString ModelSetupPanel::labelText(const QString& name) const {
    const auto it = labels_.find(name);
    return it == labels_.end() ? QString() : it->second->text();
}

void ModelSetupPanel::rebuildParameters() {
    // The plugin's own parameters (Gaussian σ and seed, the SSM order, …), from its metadata.
    while (extraForm_->rowCount() > 0)
        extraForm_->removeRow(0);
    extra_.clear();
    const std::string modelId = model_->currentData().toString().toStdString();
    const PluginEntry* model = registry_.entry("model", modelId);
    const bool needsBasis = model && model->model->needsBasis();
    basis_->setEnabled(needsBasis);
    degree_->setEnabled(needsBasis);
    rollout_->setEnabled(modelId == "linear" || modelId == "bilinear");
    std::vector<const PluginEntry*> owners{model};
    if (needsBasis)
        owners.push_back(registry_.entry("basis", basis_->currentData().toString().toStdString()));
    for (const PluginEntry* owner : owners) {
        if (!owner)
            continue;
        for (const koopman::ParameterSpec& p : owner->metadata.parameters) {
            if (isCommonParameter(p.id) || extra_.count(p.id))
                continue;
            QWidget* w = makeParameterWidget(p, this);
            connectParameterWidget(w, this, [this] { updateEstimate(); });
            extra_[p.id] = w;
            extraForm_->addRow(QString::fromStdString(p.id), w);
        }
    }
    updateEstimate();
}

nlohmann::json ModelSetupPanel::pluginParameters() const {
    nlohmann::json params = nlohmann::json::object();
    for (const auto& [name, widget] : extra_)
        params[name] = parameterWidgetValue(widget);
    return params;
}

koopman::FitRequest ModelSetupPanel::fitRequest() const {
    koopman::FitRequest request;
    koopman::ModelConfig& c = request.config;
    c.model = model_->currentData().toString().toStdString();
    const PluginEntry* model = registry_.entry("model", c.model);
    const nlohmann::json extra = pluginParameters();
    const bool needsBasis = model && model->model->needsBasis();
    if (needsBasis) {
        c.basis = basis_->currentData().toString().toStdString();
        c.basisParams["degree"] = degree_->value();
    }
    // Each widget's value goes where the schema of the plugin that declares it says.
    for (auto it = extra.begin(); it != extra.end(); ++it) {
        if (model && model->metadata.parameters.find(it.key()))
            koopman::setParameter(c, koopman::ParameterOwner::Model, it.key(), it.value());
        else if (needsBasis)
            koopman::setParameter(c, koopman::ParameterOwner::Basis, it.key(), it.value());
    }
    c.delays = delays_->value();
    c.ridge = ridge_->value();
    c.rollout = koopman::rolloutFromString(rollout_->currentText().toStdString());
    c.outputs = outputs_;
    c.inputs = inputs_;
    return request;
}

koopman::SweepRequest ModelSetupPanel::sweepRequest() const {
    koopman::SweepRequest request;
    for (const QString& b : sweepBases_->text().split(',', Qt::SkipEmptyParts))
        request.bases.push_back(b.trimmed().toStdString());
    for (const QString& m : sweepModels_->text().split(',', Qt::SkipEmptyParts))
        request.models.push_back(m.trimmed().toStdString());
    request.degreeFrom = std::min(sweepFrom_->value(), sweepTo_->value());
    request.degreeTo = std::max(sweepFrom_->value(), sweepTo_->value());
    request.delaysFrom = request.delaysTo = delays_->value();
    request.ssmBaseline = baseline_->isChecked();
    request.common = fitRequest().config;
    return request;
}

void ModelSetupPanel::updateEstimate() {
    const koopman::FitRequest request = fitRequest();
    const PluginEntry* model = registry_.entry("model", request.config.model);
    refused_ = false;
    if (!model) {
        for (auto& [key, label] : labels_)
            label->setText(QStringLiteral("—"));
        return;
    }
    const koopman::BasisPlugin* basis =
        model->model->needsBasis() ? registry_.basis(request.config.basis) : nullptr;
    try {
        const koopman::ModelDimensions dims = model->model->dimensions(request.config, basis);
        labels_[QStringLiteral("basisDim")]->setText(dimText(dims.basisDim));
        labels_[QStringLiteral("liftedDim")]->setText(dimText(dims.liftedDim));
        labels_[QStringLiteral("regressorDim")]->setText(dimText(dims.regressorDim));
        const koopman::ResourceEstimate est =
            model->model->estimate(request.config, dims, trainingSamples_, evaluatedSamples_);
        labels_[QStringLiteral("memory")]->setText(
            QStringLiteral("%1, %2 s").arg(QString::fromStdString(koopman::formatBytes(est.bytes)))
                .arg(koopman::estimatedSeconds(est.flops), 0, 'g', 3));
        labels_[QStringLiteral("memory")]->setToolTip(QString::fromStdString(est.breakdown));
        // The same two guards runFit applies: memory against what the machine has, and the
        // estimated time at the nominal rate against the request's limit.
        const double total = koopman::MemoryBudget::systemDefaultBytes();
        const double seconds = koopman::estimatedSeconds(est.flops);
        const bool tooBig = est.bytes > total;
        const bool tooLong = request.maxSeconds > 0.0 && seconds > request.maxSeconds;
        refused_ = tooBig || tooLong;
        labels_[QStringLiteral("guard")]->setText(
            tooBig ? tr("would be refused: needs %1, %2 available")
                         .arg(QString::fromStdString(koopman::formatBytes(est.bytes)),
                              QString::fromStdString(koopman::formatBytes(total)))
            : tooLong ? tr("would be refused: about %1 s of work, the limit is %2 s")
                            .arg(seconds, 0, 'g', 3)
                            .arg(request.maxSeconds, 0, 'g', 4)
                      : tr("ok"));
        labels_[QStringLiteral("guard")]->setStyleSheet(refused_ ? QStringLiteral("color: #b00020")
                                                                 : QString());
    } catch (const std::exception& e) {
        refused_ = true;
        labels_[QStringLiteral("guard")]->setText(QString::fromStdString(e.what()));
    }
}

} // namespace kw
