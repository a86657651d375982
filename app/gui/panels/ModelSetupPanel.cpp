#include "gui/panels/ModelSetupPanel.h"

#include "gui/panels/ParameterForm.h"
#include "gui/panels/SweepGridBox.h"
#include "koopman/evaluation/MemoryBudget.h"
#include "registry/PluginRegistry.h"

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QVBoxLayout>

namespace kw {

namespace {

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

QString knownIds(const PluginRegistry& registry, const std::string& kind) {
    return QString::fromStdString(registry.knownIds(kind));
}

// "int, 1 … 12", "enum: lifted, relifted": what the schema allows, for error messages.
QString schemaText(const koopman::PluginParameter& p) {
    QString text = QString::fromStdString(p.type);
    if (p.min || p.max)
        text += QStringLiteral(", %1 … %2")
                    .arg(p.min ? QString::number(*p.min) : QStringLiteral("−∞"),
                         p.max ? QString::number(*p.max) : QStringLiteral("∞"));
    QStringList choices;
    for (const std::string& c : p.choices)
        choices << QString::fromStdString(c);
    if (!choices.isEmpty())
        text += QStringLiteral(": ") + choices.join(QStringLiteral(", "));
    return text;
}

} // namespace

ModelSetupPanel::ModelSetupPanel(const PluginRegistry& registry, QWidget* parent)
    : QWidget(parent), registry_(registry), model_(new QComboBox(this)),
      basis_(new QComboBox(this)), modelForm_(new ParameterForm(this)),
      basisForm_(new ParameterForm(this)), sweep_(new SweepGridBox(registry, this)),
      fit_(new QPushButton(tr("Fit"), this)) {
    model_->setObjectName(QStringLiteral("modelCombo"));
    basis_->setObjectName(QStringLiteral("basisCombo"));
    modelForm_->setObjectName(QStringLiteral("modelParameters"));
    basisForm_->setObjectName(QStringLiteral("basisParameters"));
    for (const PluginEntry* e : registry_.entries("model"))
        model_->addItem(QString::fromStdString(e->metadata.name),
                        QString::fromStdString(e->metadata.id));
    for (const PluginEntry* e : registry_.entries("basis"))
        basis_->addItem(QString::fromStdString(e->metadata.name),
                        QString::fromStdString(e->metadata.id));

    auto* form = new QFormLayout;
    form->addRow(tr("Model"), model_);
    form->addRow(modelForm_);
    form->addRow(tr("Basis"), basis_);
    form->addRow(basisForm_);
    auto* dims = new QFormLayout;
    for (const auto& [key, title] :
         {std::pair{"basisDim", tr("Basis dimension N_h")},
          std::pair{"liftedDim", tr("Lifted dimension N")},
          std::pair{"regressorDim", tr("Regressor columns")},
          std::pair{"memory", tr("Memory estimate")}, std::pair{"guard", tr("Guard")}}) {
        auto* label = new QLabel(QStringLiteral("—"), this);
        label->setObjectName(QString::fromLatin1(key) + QStringLiteral("Label"));
        label->setTextInteractionFlags(Qt::TextSelectableByMouse);
        label->setWordWrap(true); // a long refusal wraps instead of widening the dock
        labels_[QString::fromLatin1(key)] = label;
        dims->addRow(title, label);
    }
    fit_->setObjectName(QStringLiteral("fitButton"));
    fit_->setToolTip(tr("Fit this model (F5)"));

    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addLayout(dims);
    layout->addWidget(fit_);
    layout->addWidget(sweep_);
    layout->addStretch(1);

    connect(fit_, &QPushButton::clicked, this, &ModelSetupPanel::fitRequested);
    connect(sweep_, &SweepGridBox::sweepRequested, this, &ModelSetupPanel::sweepRequested);
    connect(model_, &QComboBox::currentIndexChanged, this, [this] { rebuildModelParameters(); });
    connect(basis_, &QComboBox::currentIndexChanged, this, [this] { rebuildBasisParameters(); });
    connect(modelForm_, &ParameterForm::changed, this, &ModelSetupPanel::updateEstimate);
    connect(basisForm_, &ParameterForm::changed, this, &ModelSetupPanel::updateEstimate);
    rebuildModelParameters();
    rebuildBasisParameters();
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

void ModelSetupPanel::setDegree(int degree) {
    basisForm_->setValues({{"degree", degree}});
}
void ModelSetupPanel::setDelays(int delays) {
    modelForm_->setValues({{"delays", delays}});
}
void ModelSetupPanel::setSweepBases(const QStringList& ids) {
    sweep_->setBases(ids);
}
void ModelSetupPanel::setSweepModels(const QStringList& ids) {
    sweep_->setModels(ids);
}
void ModelSetupPanel::setSweepDegrees(int from, int to) {
    sweep_->setDegrees(from, to);
}
void ModelSetupPanel::setSweepDelays(int from, int to) {
    sweep_->setDelays(from, to);
}

QString ModelSetupPanel::labelText(const QString& name) const {
    const auto it = labels_.find(name);
    return it == labels_.end() ? QString() : it->second->text();
}

void ModelSetupPanel::rebuildModelParameters() {
    const PluginEntry* model =
        registry_.entry("model", model_->currentData().toString().toStdString());
    modelForm_->setParameters(model ? model->metadata.parameters
                                    : std::vector<koopman::PluginParameter>{});
    // A model without a lifting (the SSM) has no basis to choose.
    const bool needsBasis = model && model->model->needsBasis();
    basis_->setEnabled(needsBasis);
    basisForm_->setEnabled(needsBasis);
}

void ModelSetupPanel::rebuildBasisParameters() {
    const PluginEntry* basis =
        registry_.entry("basis", basis_->currentData().toString().toStdString());
    basisForm_->setParameters(basis ? basis->metadata.parameters
                                    : std::vector<koopman::PluginParameter>{});
}

koopman::FitRequest ModelSetupPanel::fitRequest() const {
    koopman::FitRequest request;
    koopman::ModelConfig& c = request.config;
    c.model = model_->currentData().toString().toStdString();
    const PluginEntry* model = registry_.entry("model", c.model);
    if (model && model->model->needsBasis()) {
        c.basis = basis_->currentData().toString().toStdString();
        c.basisParams = basisForm_->values();
    }
    // ModelConfig holds the model's parameters as fields of its own.
    const nlohmann::json params = modelForm_->values();
    c.delays = params.value("delays", c.delays);
    c.ridge = params.value("ridge", c.ridge);
    c.rollout = koopman::rolloutFromString(
        params.value("rollout", std::string(koopman::toString(c.rollout))));
    c.order = params.value("order", c.order);
    c.outputs = outputs_;
    c.inputs = inputs_;
    return request;
}

koopman::SweepRequest ModelSetupPanel::sweepRequest() const {
    return sweep_->request(fitRequest().config);
}

nlohmann::json ModelSetupPanel::state() const {
    return {
        {"model", model_->currentData().toString().toStdString()},
        {"model_params", modelForm_->values()},
        {"basis", basis_->currentData().toString().toStdString()},
        {"basis_params", basisForm_->values()},
        {"remembered",
         {{"model_params", modelForm_->remembered()}, {"basis_params", basisForm_->remembered()}}},
        {"sweep", sweep_->state()}};
}

QString ModelSetupPanel::setState(const nlohmann::json& s) {
    if (!s.is_object())
        return tr("setup: expected an object");
    // Values set for other plugins' parameters (the SSM's order while a KLM is shown) come
    // back when such a plugin is chosen; they are checked then, against its bounds.
    const nlohmann::json remembered = s.value("remembered", nlohmann::json::object());
    modelForm_->remember(remembered.value("model_params", nlohmann::json::object()));
    basisForm_->remember(remembered.value("basis_params", nlohmann::json::object()));
    for (const char* kind : {"model", "basis"}) {
        if (!s.contains(kind) || !s[kind].is_string())
            return tr("setup.%1: expected a plugin id").arg(QLatin1String(kind));
        const std::string id = s[kind].get<std::string>();
        if (!registry_.entry(kind, id))
            return tr("setup.%1: no %1 plugin '%2' is loaded (known: %3)")
                .arg(QLatin1String(kind), QString::fromStdString(id), knownIds(registry_, kind));
        QComboBox* combo = std::string(kind) == "model" ? model_ : basis_;
        combo->setCurrentIndex(combo->findData(QString::fromStdString(id)));
    }
    for (const auto& [key, form, owner] : {std::tuple{"model_params", modelForm_, "model"},
                                           std::tuple{"basis_params", basisForm_, "basis"}}) {
        if (!s.contains(key) || !s[key].is_object())
            return tr("setup.%1: expected an object of parameter values").arg(QLatin1String(key));
        const std::vector<std::string> rejected = form->setValues(s[key]);
        if (!rejected.empty()) {
            const std::string& id = rejected.front();
            const koopman::PluginParameter* p = form->parameter(id);
            return p ? tr("setup.%1.%2: %3 is not a valid value (%4 '%5': %6)")
                           .arg(QLatin1String(key), QString::fromStdString(id),
                                QString::fromStdString(s[key][id].dump()), QLatin1String(owner),
                                QString::fromStdString(s[owner].get<std::string>()), schemaText(*p))
                     : tr("setup.%1.%2: %4 '%3' has no such parameter")
                           .arg(QLatin1String(key), QString::fromStdString(id),
                                QString::fromStdString(s[owner].get<std::string>()),
                                QLatin1String(owner));
        }
    }
    if (!s.contains("sweep"))
        return tr("setup.sweep: missing");
    if (const QString e = sweep_->setState(s["sweep"]); !e.isEmpty())
        return QStringLiteral("setup.") + e;
    return {};
}

void ModelSetupPanel::updateEstimate() {
    const bool wasRefused = refused_;
    showEstimate();
    fit_->setEnabled(!refused_);
    if (refused_ != wasRefused)
        emit refusalChanged(refused_);
}

void ModelSetupPanel::showEstimate() {
    const koopman::FitRequest request = fitRequest();
    const PluginEntry* model = registry_.entry("model", request.config.model);
    refused_ = false;
    if (!model) {
        for (auto& [key, label] : labels_)
            label->setText(QStringLiteral("—"));
        refused_ = true;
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
            QStringLiteral("%1, %2 s")
                .arg(QString::fromStdString(koopman::formatBytes(est.bytes)))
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
