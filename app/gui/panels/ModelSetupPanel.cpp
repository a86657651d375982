#include "gui/panels/ModelSetupPanel.h"

#include "gui/panels/ElidedLabel.h"
#include "gui/panels/ParameterForm.h"
#include "gui/panels/SweepGridBox.h"
#include "koopman/evaluation/FitGuard.h"
#include "koopman/evaluation/MemoryBudget.h"
#include "koopman/schema/FitParameters.h"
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
QString schemaText(const koopman::ParameterSpec& p) {
    QString text = QString::fromLatin1(koopman::toString(p.type));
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

/// The run's own parameters (not a plugin's): described in the schema's words, so that the
/// form, the workspace and the bounds checks are the plugins' own (docs/parameters.md).
const std::vector<koopman::ParameterSpec>& runParameterSpecs() {
    static const std::vector<koopman::ParameterSpec> parameters =
        koopman::ParameterSchema::fromJson(nlohmann::json::parse(R"([
              {"name": "horizon", "label": "h", "type": "int", "default": 0, "min": 0,
               "max": 100000,
               "description": "Also score h-step-ahead predictions (0: free run only)."},
              {"name": "max_memory", "type": "double", "default": 0, "min": 0, "unit": "GiB",
               "description": "Refuse a fit (or the sweep's fits together) needing more memory than this; 0: 70 % of what the machine has."}
            ])"),
                                           "run", "the setup's run parameters")
            .parameters;
    return parameters;
}

constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;

} // namespace

ModelSetupPanel::ModelSetupPanel(const PluginRegistry& registry, QWidget* parent)
    : QWidget(parent), registry_(registry), model_(new QComboBox(this)),
      basis_(new QComboBox(this)), modelForm_(new ParameterForm(this)),
      basisForm_(new ParameterForm(this)), runForm_(new ParameterForm(this)),
      sweep_(new SweepGridBox(registry, this)), fit_(new QPushButton(tr("Fit"), this)) {
    model_->setObjectName(QStringLiteral("modelCombo"));
    basis_->setObjectName(QStringLiteral("basisCombo"));
    modelForm_->setObjectName(QStringLiteral("modelParameters"));
    basisForm_->setObjectName(QStringLiteral("basisParameters"));
    runForm_->setObjectName(QStringLiteral("runParameters"));
    runForm_->setParameters(runParameterSpecs());
    // The combos' width does not follow the longest plugin name: the dock stays narrow.
    for (QComboBox* combo : {model_, basis_}) {
        combo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        combo->setMinimumContentsLength(14);
    }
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
    form->addRow(runForm_);
    auto* dims = new QFormLayout;
    dims->setLabelAlignment(Qt::AlignLeft | Qt::AlignTop); // "Guard" beside its first line
    for (const auto& [key, title] :
         {std::pair{"basisDim", tr("Basis dimension N_h")},
          std::pair{"liftedDim", tr("Lifted dimension N")},
          std::pair{"regressorDim", tr("Regressor columns")},
          std::pair{"memory", tr("Memory estimate")}, std::pair{"guard", tr("Guard")}}) {
        // A refusal wraps into three lines at most (the rest in the tooltip): a long
        // text never widens the dock or grows the window.
        QLabel* label = std::string(key) == "guard" ? new ElidedLabel(3, this)
                                                    : new QLabel(QStringLiteral("—"), this);
        label->setText(QStringLiteral("—"));
        label->setObjectName(QString::fromLatin1(key) + QStringLiteral("Label"));
        if (std::string(key) != "guard") {
            label->setTextInteractionFlags(Qt::TextSelectableByMouse);
            label->setWordWrap(true); // "3.7 MiB, about 2 min on this machine" wraps
        }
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
    connect(runForm_, &ParameterForm::changed, this, &ModelSetupPanel::updateEstimate);
    connect(sweep_, &SweepGridBox::changed, this, &ModelSetupPanel::updateSweepVerdict);
    rebuildModelParameters();
    rebuildBasisParameters();
}

void ModelSetupPanel::setSession(std::shared_ptr<const koopman::Session> session) {
    session_ = std::move(session);
    if (session_) {
        outputs_ = session_->outputCount();
        inputs_ = session_->inputCount();
    }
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
    modelForm_->setParameters(model ? model->metadata.parameters.parameters
                                    : std::vector<koopman::ParameterSpec>{});
    // A model without a lifting (the SSM) has no basis to choose.
    const bool needsBasis = model && model->model->needsBasis();
    basis_->setEnabled(needsBasis);
    basisForm_->setEnabled(needsBasis);
}

void ModelSetupPanel::rebuildBasisParameters() {
    const PluginEntry* basis =
        registry_.entry("basis", basis_->currentData().toString().toStdString());
    basisForm_->setParameters(basis ? basis->metadata.parameters.parameters
                                    : std::vector<koopman::ParameterSpec>{});
}

koopman::FitRequest ModelSetupPanel::fitRequest() const {
    koopman::FitRequest request;
    koopman::ModelConfig& c = request.config;
    c.model = model_->currentData().toString().toStdString();
    const PluginEntry* model = registry_.entry("model", c.model);
    // Each value goes where the schema puts it (docs/parameters.md): a ModelConfig member
    // (delays, ridge, rollout, seed) or its plugin's own namespace.
    if (model && model->model->needsBasis()) {
        c.basis = basis_->currentData().toString().toStdString();
        const nlohmann::json basisValues = basisForm_->values(); // items() does not own it
        for (const auto& [id, value] : basisValues.items())
            koopman::setParameter(c, koopman::ParameterOwner::Basis, id, value);
    }
    const nlohmann::json modelValues = modelForm_->values();
    for (const auto& [id, value] : modelValues.items())
        koopman::setParameter(c, koopman::ParameterOwner::Model, id, value);
    c.outputs = outputs_;
    c.inputs = inputs_;
    const nlohmann::json run = runForm_->values();
    request.horizon = run.value("horizon", 0);
    request.maxMemoryBytes = run.value("max_memory", 0.0) * kGiB;
    request.rate = rate_;
    return request;
}

koopman::SweepRequest ModelSetupPanel::sweepRequest() const {
    const koopman::FitRequest fit = fitRequest();
    koopman::SweepRequest r = sweep_->request(fit.config);
    r.horizon = fit.horizon;
    r.maxMemoryBytes = fit.maxMemoryBytes;
    r.rate = rate_;
    return r;
}

void ModelSetupPanel::setMachineRate(const koopman::MachineRate& rate) {
    rate_ = rate;
    updateEstimate();
}

nlohmann::json ModelSetupPanel::state() const {
    return {
        {"model", model_->currentData().toString().toStdString()},
        {"model_params", modelForm_->values()},
        {"basis", basis_->currentData().toString().toStdString()},
        {"basis_params", basisForm_->values()},
        {"run_params", runForm_->values()},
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
            const koopman::ParameterSpec* p = form->parameter(id);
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
    // The horizon and memory limit came with workspace version 2's later files: a file
    // without them keeps the defaults.
    if (s.contains("run_params")) {
        if (!s["run_params"].is_object())
            return tr("setup.run_params: expected an object of parameter values");
        const std::vector<std::string> rejected = runForm_->setValues(s["run_params"]);
        if (!rejected.empty()) {
            const std::string& id = rejected.front();
            const koopman::ParameterSpec* p = runForm_->parameter(id);
            return p ? tr("setup.run_params.%1: %2 is not a valid value (%3)")
                           .arg(QString::fromStdString(id),
                                QString::fromStdString(s["run_params"][id].dump()), schemaText(*p))
                     : tr("setup.run_params.%1: no such parameter (known: horizon, max_memory)")
                           .arg(QString::fromStdString(id));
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
    fit_->setToolTip(refused_ ? tr("Not now: %1").arg(labels_[QStringLiteral("guard")]->text())
                              : tr("Fit this model (F5)"));
    if (refused_ != wasRefused)
        emit refusalChanged(refused_);
    updateSweepVerdict(); // the sweep shares the fit's parameters
}

void ModelSetupPanel::updateSweepVerdict() {
    const bool wasRefused = sweepRefused_;
    QString refusal;
    QString summary;
    if (!session_) {
        refusal = tr("open a session first");
    } else {
        try {
            // The guard of every cell, as runSweep will ask it (koopman::planSweep).
            const std::vector<koopman::PlannedCell> cells =
                koopman::planSweep(*session_, sweepRequest(), registry_.lookup());
            int refused = 0;
            double work = 0.0;
            const std::string* firstReason = nullptr;
            for (const koopman::PlannedCell& c : cells) {
                if (c.refusal.empty()) {
                    work += c.work;
                } else {
                    ++refused;
                    if (!firstReason)
                        firstReason = &c.refusal;
                }
            }
            if (cells.empty() || refused == int(cells.size()))
                refusal =
                    tr("every cell would be refused: %1")
                        .arg(firstReason ? QString::fromStdString(*firstReason) : tr("no cells"));
            else
                summary = (refused > 0 ? tr("%1 cells (%2 would be refused), %3 of work %4")
                                             .arg(cells.size())
                                             .arg(refused)
                                       : tr("%1 cells, %3 of work %4").arg(cells.size()))
                              .arg(QString::fromStdString(koopman::durationInWords(
                                       koopman::estimatedSeconds(work, rate_.flopsPerSecond))),
                                   rate_.source == "nominal" ? tr("at the nominal 2 GFLOP/s")
                                                             : tr("on this machine"));
        } catch (const std::exception& e) {
            refusal = QString::fromStdString(e.what()); // a bad grid: checkRequest's words
        }
    }
    sweepRefused_ = !refusal.isEmpty();
    sweep_->setVerdict(refusal, summary);
    if (sweepRefused_ != wasRefused)
        emit sweepRefusalChanged(sweepRefused_);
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
    try {
        // The guard of runFit itself (koopman::assessFit): the same pair count, the same
        // memory and time limits, the same words.
        const koopman::PluginLookup lookup = registry_.lookup();
        const koopman::GuardVerdict v =
            session_
                ? koopman::assessFit(*session_, request, lookup)
                : koopman::assessFit(koopman::FitSizes{inputs_, outputs_, 0, 0}, request, lookup);
        labels_[QStringLiteral("basisDim")]->setText(dimText(v.dims.basisDim));
        labels_[QStringLiteral("liftedDim")]->setText(dimText(v.dims.liftedDim));
        labels_[QStringLiteral("regressorDim")]->setText(dimText(v.dims.regressorDim));
        // The time in words at the rate the fit will be guarded at: "about 3 min on this
        // machine" once the host's rate is measured, the nominal guess until then.
        labels_[QStringLiteral("memory")]->setText(
            tr("%1, %2 %3")
                .arg(QString::fromStdString(koopman::formatBytes(v.estimate.bytes)),
                     QString::fromStdString(koopman::durationInWords(v.seconds)),
                     rate_.source == "nominal" ? tr("at the nominal 2 GFLOP/s")
                                               : tr("on this machine")));
        labels_[QStringLiteral("memory")]->setToolTip(
            tr("%1\n%2 floating-point operations at %3 GFLOP/s (%4)")
                .arg(QString::fromStdString(v.estimate.breakdown))
                .arg(v.estimate.flops, 0, 'g', 3)
                .arg(rate_.flopsPerSecond / 1e9, 0, 'g', 3)
                .arg(QString::fromStdString(rate_.source)));
        refused_ = v.refused();
        auto* guard = static_cast<ElidedLabel*>(labels_[QStringLiteral("guard")]);
        guard->setToolTip(QString::fromStdString(v.reason));
        guard->setFullText(
            refused_ ? tr("would be refused: %1").arg(QString::fromStdString(v.reason)) : tr("ok"));
        labels_[QStringLiteral("guard")]->setStyleSheet(refused_ ? QStringLiteral("color: #b00020")
                                                                 : QString());
    } catch (const std::exception& e) {
        refused_ = true;
        auto* guard = static_cast<ElidedLabel*>(labels_[QStringLiteral("guard")]);
        guard->setToolTip(QString::fromStdString(e.what()));
        guard->setFullText(QString::fromStdString(e.what()));
    }
}

} // namespace kw
