#include "gui/panels/SweepGridBox.h"

#include "gui/panels/ElidedLabel.h"
#include "gui/panels/ParameterWidgets.h"
#include "registry/PluginRegistry.h"

#include <QCheckBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <limits>

namespace kw {

namespace {

QHBoxLayout* rangeRow(QSpinBox* from, QSpinBox* to, QWidget* parent) {
    auto* row = new QHBoxLayout;
    row->addWidget(from);
    row->addWidget(new QLabel(QStringLiteral("–"), parent));
    row->addWidget(to);
    return row;
}

QString joined(const nlohmann::json& list) {
    QStringList ids;
    for (const auto& id : list)
        ids << QString::fromStdString(id.get<std::string>());
    return ids.join(QLatin1Char(','));
}

} // namespace

SweepGridBox::SweepGridBox(const PluginRegistry& registry, QWidget* parent)
    : QGroupBox(tr("Sweep (Algorithm 1)"), parent), registry_(registry),
      bases_(new QLineEdit(this)), models_(new QLineEdit(this)), degreeFrom_(new QSpinBox(this)),
      degreeTo_(new QSpinBox(this)), delaysFrom_(new QSpinBox(this)), delaysTo_(new QSpinBox(this)),
      baseline_(new QCheckBox(tr("SSM baseline"), this)), validation_(new NumberSpinBox(this)),
      sweep_(new QPushButton(tr("Sweep"), this)), verdict_(new ElidedLabel(2, this)) {
    bases_->setObjectName(QStringLiteral("sweepBases"));
    models_->setObjectName(QStringLiteral("sweepModels"));
    degreeFrom_->setObjectName(QStringLiteral("sweepDegreeFrom"));
    degreeTo_->setObjectName(QStringLiteral("sweepDegreeTo"));
    delaysFrom_->setObjectName(QStringLiteral("sweepDelaysFrom"));
    delaysTo_->setObjectName(QStringLiteral("sweepDelaysTo"));
    baseline_->setObjectName(QStringLiteral("sweepBaseline"));
    validation_->setObjectName(QStringLiteral("sweepValidation"));
    // Every loaded basis, and every loaded model that lifts (a model without a basis is the
    // baseline, which has its own check box).
    QStringList bases;
    for (const PluginEntry* e : registry_.entries("basis"))
        bases << QString::fromStdString(e->metadata.id);
    QStringList models;
    for (const PluginEntry* e : registry_.entries("model"))
        if (e->model->needsBasis())
            models << QString::fromStdString(e->metadata.id);
    bases_->setText(bases.join(QLatin1Char(',')));
    models_->setText(models.join(QLatin1Char(',')));
    bases_->setToolTip(tr("Basis plugin ids, comma-separated"));
    models_->setToolTip(tr("Model plugin ids, comma-separated"));
    baseline_->setChecked(true);
    // F of METHOD.md §8 lies in the open interval (0, 1).
    const koopman::SweepRequest defaults;
    validation_->setRange(std::nextafter(0.0, 1.0), std::nextafter(1.0, 0.0));
    validation_->setSingleStep(0.05);
    validation_->setValue(defaults.validationFraction);
    validation_->setToolTip(
        tr("F: the last fraction of every training part held out to choose the degree"));
    updateBounds();
    degreeFrom_->setValue(degreeFrom_->minimum());
    degreeTo_->setValue(std::max(degreeFrom_->minimum(), std::min(degreeTo_->maximum(), 2)));
    delaysFrom_->setValue(std::max(delaysFrom_->minimum(), defaults.delaysFrom));
    delaysTo_->setValue(std::max(delaysTo_->minimum(), defaults.delaysTo));

    auto* form = new QFormLayout;
    form->addRow(tr("Bases"), bases_);
    form->addRow(tr("Models"), models_);
    form->addRow(tr("Degrees ρ"), rangeRow(degreeFrom_, degreeTo_, this));
    form->addRow(tr("Delays d"), rangeRow(delaysFrom_, delaysTo_, this));
    form->addRow(tr("Validation F"), validation_);
    form->addRow(QString(), baseline_);
    sweep_->setObjectName(QStringLiteral("sweepButton"));
    sweep_->setToolTip(tr("Run Algorithm 1 over every combination (F6)"));
    verdict_->setObjectName(QStringLiteral("sweepGuardLabel"));
    auto* layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addWidget(verdict_);
    layout->addWidget(sweep_);
    connect(sweep_, &QPushButton::clicked, this, &SweepGridBox::sweepRequested);
    connect(bases_, &QLineEdit::textChanged, this, &SweepGridBox::updateBounds);
    connect(models_, &QLineEdit::textChanged, this, &SweepGridBox::updateBounds);
    connect(baseline_, &QCheckBox::toggled, this, &SweepGridBox::updateBounds);
    for (QLineEdit* list : {bases_, models_})
        connect(list, &QLineEdit::textChanged, this, &SweepGridBox::changed);
    for (QSpinBox* box : {degreeFrom_, degreeTo_, delaysFrom_, delaysTo_})
        connect(box, &QSpinBox::valueChanged, this, &SweepGridBox::changed);
    connect(baseline_, &QCheckBox::toggled, this, &SweepGridBox::changed);
    connect(validation_, &QDoubleSpinBox::valueChanged, this, &SweepGridBox::changed);
}

void SweepGridBox::setVerdict(const QString& refusal, const QString& summary) {
    sweep_->setEnabled(refusal.isEmpty());
    sweep_->setToolTip(refusal.isEmpty() ? tr("Run Algorithm 1 over every combination (F6)")
                                         : tr("Not now: %1").arg(refusal));
    verdict_->setToolTip(refusal.isEmpty() ? summary : refusal);
    verdict_->setFullText(refusal.isEmpty() ? summary : tr("would be refused: %1").arg(refusal));
    verdict_->setStyleSheet(refusal.isEmpty() ? QString() : QStringLiteral("color: #b00020"));
}

QString SweepGridBox::verdictText() const {
    return verdict_->text();
}

QStringList SweepGridBox::ids(const QLineEdit* list) const {
    QStringList out;
    for (const QString& id : list->text().split(QLatin1Char(','), Qt::SkipEmptyParts))
        out << id.trimmed();
    return out;
}

std::pair<int, int> SweepGridBox::commonBounds(const std::string& kind, const QStringList& ids,
                                               const std::string& name) const {
    std::vector<const PluginEntry*> owners;
    for (const QString& id : ids)
        if (const PluginEntry* e = registry_.entry(kind, id.toStdString()))
            owners.push_back(e);
    if (owners.empty())
        owners = registry_.entries(kind);
    int lo = std::numeric_limits<int>::min();
    int hi = std::numeric_limits<int>::max();
    bool found = false;
    for (const PluginEntry* e : owners)
        for (const koopman::ParameterSpec& p : e->metadata.parameters)
            if (p.id == name) {
                found = true;
                if (p.min)
                    lo = std::max(lo, int(std::ceil(*p.min)));
                if (p.max)
                    hi = std::min(hi, int(std::floor(*p.max)));
            }
    // Degrees and delays are counts: without a stated minimum, 0.
    if (!found)
        return {0, std::numeric_limits<int>::max()};
    if (lo == std::numeric_limits<int>::min())
        lo = 0;
    return {lo, std::max(lo, hi)}; // plugins that share no value: the core's check says so
}

void SweepGridBox::updateBounds() {
    const auto [degreeLo, degreeHi] = commonBounds("basis", ids(bases_), "degree");
    degreeFrom_->setRange(degreeLo, degreeHi);
    degreeTo_->setRange(degreeLo, degreeHi);
    QStringList models = ids(models_);
    if (baseline_->isChecked())
        models << QString::fromStdString(koopman::SweepRequest().baselineModel);
    const auto [delaysLo, delaysHi] = commonBounds("model", models, "delays");
    delaysFrom_->setRange(delaysLo, delaysHi);
    delaysTo_->setRange(delaysLo, delaysHi);
}

koopman::SweepRequest SweepGridBox::request(const koopman::ModelConfig& common) const {
    koopman::SweepRequest r;
    for (const QString& b : ids(bases_))
        r.bases.push_back(b.toStdString());
    for (const QString& m : ids(models_))
        r.models.push_back(m.toStdString());
    r.degreeFrom = std::min(degreeFrom_->value(), degreeTo_->value());
    r.degreeTo = std::max(degreeFrom_->value(), degreeTo_->value());
    r.delaysFrom = std::min(delaysFrom_->value(), delaysTo_->value());
    r.delaysTo = std::max(delaysFrom_->value(), delaysTo_->value());
    r.ssmBaseline = baseline_->isChecked();
    r.validationFraction = validation_->value();
    r.common = common;
    return r;
}

nlohmann::json SweepGridBox::state() const {
    nlohmann::json bases = nlohmann::json::array();
    for (const QString& b : ids(bases_))
        bases.push_back(b.toStdString());
    nlohmann::json models = nlohmann::json::array();
    for (const QString& m : ids(models_))
        models.push_back(m.toStdString());
    return {{"bases", bases},
            {"models", models},
            {"degrees", {degreeFrom_->value(), degreeTo_->value()}},
            {"delays", {delaysFrom_->value(), delaysTo_->value()}},
            {"baseline", baseline_->isChecked()},
            {"validation_fraction", validation_->value()}};
}

QString SweepGridBox::setState(const nlohmann::json& s) {
    if (!s.is_object())
        return tr("sweep: expected an object");
    auto idList = [&s](const char* key) {
        return s.contains(key) && s[key].is_array() &&
               std::all_of(s[key].begin(), s[key].end(),
                           [](const nlohmann::json& v) { return v.is_string(); });
    };
    auto range = [&s](const char* key) {
        return s.contains(key) && s[key].is_array() && s[key].size() == 2 &&
               s[key][0].is_number_integer() && s[key][1].is_number_integer();
    };
    if (!idList("bases"))
        return tr("sweep.bases: expected a list of basis ids");
    if (!idList("models"))
        return tr("sweep.models: expected a list of model ids");
    if (!range("degrees"))
        return tr("sweep.degrees: expected [from, to]");
    if (!range("delays"))
        return tr("sweep.delays: expected [from, to]");
    if (!s.contains("baseline") || !s["baseline"].is_boolean())
        return tr("sweep.baseline: expected true or false");
    if (!s.contains("validation_fraction") || !s["validation_fraction"].is_number())
        return tr("sweep.validation_fraction: expected a number in (0, 1)");
    bases_->setText(joined(s["bases"]));
    models_->setText(joined(s["models"]));
    baseline_->setChecked(s["baseline"].get<bool>());
    auto setRange = [](QSpinBox* from, QSpinBox* to, const nlohmann::json& r,
                       const QString& field) {
        for (int i = 0; i < 2; ++i) {
            QSpinBox* box = i == 0 ? from : to;
            const int v = r[std::size_t(i)].get<int>();
            if (v < box->minimum() || v > box->maximum())
                return tr("%1: %2 is outside %3 … %4 (the listed plugins' bounds)")
                    .arg(field)
                    .arg(v)
                    .arg(box->minimum())
                    .arg(box->maximum());
            box->setValue(v);
        }
        return QString();
    };
    if (QString e = setRange(degreeFrom_, degreeTo_, s["degrees"], QStringLiteral("sweep.degrees"));
        !e.isEmpty())
        return e;
    if (QString e = setRange(delaysFrom_, delaysTo_, s["delays"], QStringLiteral("sweep.delays"));
        !e.isEmpty())
        return e;
    const double f = s["validation_fraction"].get<double>();
    if (!(f >= validation_->minimum() && f <= validation_->maximum()))
        return tr("sweep.validation_fraction: %1 is not in (0, 1)").arg(f);
    validation_->setValue(f);
    return {};
}

void SweepGridBox::setBases(const QStringList& ids) {
    bases_->setText(ids.join(QLatin1Char(',')));
}
void SweepGridBox::setModels(const QStringList& ids) {
    models_->setText(ids.join(QLatin1Char(',')));
}
void SweepGridBox::setDegrees(int from, int to) {
    degreeFrom_->setValue(from);
    degreeTo_->setValue(to);
}
void SweepGridBox::setDelays(int from, int to) {
    delaysFrom_->setValue(from);
    delaysTo_->setValue(to);
}

} // namespace kw
