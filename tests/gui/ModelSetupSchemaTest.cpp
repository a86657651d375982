// The Model setup dock builds its widgets from the plugins' metadata alone: for every loaded
// model and basis plugin (the project's and the test fixtures), each parameter has exactly
// one widget whose minimum, maximum, default and choices are the metadata's, and no widget
// exists that the metadata does not list. The sweep's ranges are what every listed plugin
// allows.
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/ParameterForm.h"
#include "gui/panels/ParameterWidgets.h"
#include "registry/PluginRegistry.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QSpinBox>
#include <QtTest>

#include <limits>

namespace {

// One widget against its schema entry; returns "" or what differs.
QString compare(const QWidget* w, const koopman::ParameterSpec& p) {
    const QString id = QString::fromStdString(p.id);
    if (!w)
        return id + QStringLiteral(": no widget");
    if (p.type == koopman::ParameterType::Int) {
        const auto* s = qobject_cast<const QSpinBox*>(w);
        if (!s)
            return id + QStringLiteral(": not a spin box");
        const int lo = p.min ? int(*p.min) : std::numeric_limits<int>::min();
        const int hi = p.max ? int(*p.max) : std::numeric_limits<int>::max();
        if (s->minimum() != lo || s->maximum() != hi)
            return QStringLiteral("%1: range %2 … %3, metadata %4 … %5")
                .arg(id)
                .arg(s->minimum())
                .arg(s->maximum())
                .arg(lo)
                .arg(hi);
        if (s->value() != p.defaultValue.get<int>())
            return QStringLiteral("%1: value %2, default %3")
                .arg(id)
                .arg(s->value())
                .arg(p.defaultValue.get<int>());
    } else if (p.type == koopman::ParameterType::Double) {
        const auto* s = qobject_cast<const QDoubleSpinBox*>(w);
        if (!s)
            return id + QStringLiteral(": not a double spin box");
        const double lo = p.min ? *p.min : -std::numeric_limits<double>::max();
        const double hi = p.max ? *p.max : std::numeric_limits<double>::max();
        if (s->minimum() != lo || s->maximum() != hi)
            return QStringLiteral("%1: range %2 … %3, metadata %4 … %5")
                .arg(id)
                .arg(s->minimum())
                .arg(s->maximum())
                .arg(lo)
                .arg(hi);
        if (s->value() != p.defaultValue.get<double>())
            return QStringLiteral("%1: value %2, default %3")
                .arg(id)
                .arg(s->value())
                .arg(p.defaultValue.get<double>());
    } else if (p.type == koopman::ParameterType::Enum) {
        const auto* c = qobject_cast<const QComboBox*>(w);
        if (!c)
            return id + QStringLiteral(": not a combo box");
        QStringList choices;
        for (int i = 0; i < c->count(); ++i)
            choices << c->itemText(i);
        QStringList expected;
        for (const std::string& s : p.choices)
            expected << QString::fromStdString(s);
        if (choices != expected)
            return QStringLiteral("%1: choices %2, metadata %3")
                .arg(id, choices.join(','), expected.join(','));
        if (c->currentText().toStdString() != p.defaultValue.get<std::string>())
            return QStringLiteral("%1: value %2").arg(id, c->currentText());
    } else if (p.type == koopman::ParameterType::Bool) {
        const auto* c = qobject_cast<const QCheckBox*>(w);
        if (!c || c->isChecked() != (p.defaultValue.is_boolean() && p.defaultValue.get<bool>()))
            return id + QStringLiteral(": not a check box at its default");
    } else if (!qobject_cast<const QLineEdit*>(w)) {
        return id + QStringLiteral(": not a line edit");
    }
    return {};
}

QString compareForm(const kw::ParameterForm* form, const kw::PluginEntry& plugin) {
    const nlohmann::json values = form->values();
    if (values.size() != plugin.metadata.parameters.size())
        return QStringLiteral("%1: %2 widgets for %3 parameters (%4)")
            .arg(QString::fromStdString(plugin.metadata.id))
            .arg(values.size())
            .arg(plugin.metadata.parameters.size())
            .arg(QString::fromStdString(values.dump()));
    for (const koopman::ParameterSpec& p : plugin.metadata.parameters)
        if (const QString e = compare(form->widget(p.id), p); !e.isEmpty())
            return QString::fromStdString(plugin.metadata.id) + QStringLiteral(": ") + e;
    return {};
}

} // namespace

class ModelSetupSchemaTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;

private slots:
    void initTestCase() {
        registry_ = std::make_unique<kw::PluginRegistry>(
            QStringList{QStringLiteral(KW_PLUGIN_DIR), QStringLiteral(KW_TEST_PLUGIN_DIR)});
        registry_->load();
        QVERIFY(registry_->entries("model").size() >= 4);
        QVERIFY(registry_->entries("basis").size() >= 5);
    }

    void everyModelWidgetIsItsMetadata() {
        for (const kw::PluginEntry* plugin : registry_->entries("model")) {
            kw::ModelSetupPanel panel(*registry_); // fresh: nothing set by hand carries over
            panel.setModel(QString::fromStdString(plugin->metadata.id));
            const QString e = compareForm(panel.modelParameters(), *plugin);
            QVERIFY2(e.isEmpty(), qPrintable(e));
            // The basis choice follows what the model needs.
            QCOMPARE(panel.basisParameters()->isEnabled(), plugin->model->needsBasis());
        }
    }

    void everyBasisWidgetIsItsMetadata() {
        for (const kw::PluginEntry* plugin : registry_->entries("basis")) {
            kw::ModelSetupPanel panel(*registry_);
            panel.setBasis(QString::fromStdString(plugin->metadata.id));
            const QString e = compareForm(panel.basisParameters(), *plugin);
            QVERIFY2(e.isEmpty(), qPrintable(e));
        }
    }

    void aValueSetByHandMovesToTheNextPluginWithinItsBounds() {
        kw::ModelSetupPanel panel(*registry_);
        panel.setBasis(QStringLiteral("gaussian"));
        panel.setDegree(500); // the Gaussian allows 100000 centres
        QCOMPARE(panel.fitRequest().config.degree(), 500);
        panel.setBasis(QStringLiteral("hermite")); // 500 is out of Hermite's bounds: its default
        QCOMPARE(panel.fitRequest().config.degree(), registry_->entry("basis", "hermite")
                                                         ->metadata.parameters.parameters.front()
                                                         .defaultValue.get<int>());
        panel.setDegree(4);
        panel.setBasis(QStringLiteral("monomial"));
        QCOMPARE(panel.fitRequest().config.degree(), 4);
        // Model and basis parameters are separate: the SSM's order never reaches the basis.
        panel.setModel(QStringLiteral("ssm"));
        kw::setParameterWidgetValue(panel.modelParameters()->widget("order"), 3);
        QCOMPARE(panel.fitRequest().config.modelParams.value("order", 0), 3);
        QVERIFY(!panel.fitRequest().config.basisParams.contains("order"));
        panel.setModel(QStringLiteral("linear"));
        QVERIFY(!panel.modelParameters()->widget("order"));
        QVERIFY(panel.modelParameters()->widget("rollout"));
        panel.setModel(QStringLiteral("nonlinear"));
        QVERIFY(!panel.modelParameters()->widget("rollout")); // the KNM's metadata has none
    }

    void sweepRangesAreWhatEveryListedPluginAllows() {
        kw::ModelSetupPanel panel(*registry_);
        auto* from = panel.findChild<QSpinBox*>(QStringLiteral("sweepDegreeFrom"));
        auto* to = panel.findChild<QSpinBox*>(QStringLiteral("sweepDegreeTo"));
        auto* delays = panel.findChild<QSpinBox*>(QStringLiteral("sweepDelaysTo"));
        QVERIFY(from && to && delays);
        panel.setSweepBases({QStringLiteral("gaussian")});
        QCOMPARE(to->maximum(), 100000);
        panel.setSweepBases({QStringLiteral("gaussian"), QStringLiteral("monomial")});
        QCOMPARE(to->maximum(), 12);
        QCOMPARE(from->minimum(), 1);
        panel.setSweepModels({QStringLiteral("linear"), QStringLiteral("nonlinear")});
        QCOMPARE(delays->maximum(), 50);
        QCOMPARE(delays->minimum(), 0);
    }
};

QTEST_MAIN(ModelSetupSchemaTest)
#include "ModelSetupSchemaTest.moc"
