#include "gui/panels/ParameterWidgets.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QSpinBox>

#include <limits>

namespace kw {

QWidget* makeParameterWidget(const koopman::ParameterSpec& p, QWidget* parent) {
    const QString tip = QString::fromStdString(p.help);
    QWidget* w = nullptr;
    if (p.type == koopman::ParameterType::Int) {
        auto* s = new QSpinBox(parent);
        s->setRange(p.min ? int(*p.min) : std::numeric_limits<int>::min(),
                    p.max ? int(*p.max) : std::numeric_limits<int>::max());
        s->setValue(p.defaultValue.is_number() ? p.defaultValue.get<int>() : 0);
        w = s;
    } else if (p.type == koopman::ParameterType::Double) {
        auto* s = new QDoubleSpinBox(parent);
        s->setDecimals(6);
        s->setRange(p.min ? *p.min : -1e12, p.max ? *p.max : 1e12);
        s->setValue(p.defaultValue.is_number() ? p.defaultValue.get<double>() : 0.0);
        w = s;
    } else if (p.type == koopman::ParameterType::Bool) {
        auto* c = new QCheckBox(parent);
        c->setChecked(p.defaultValue.is_boolean() && p.defaultValue.get<bool>());
        w = c;
    } else if (p.type == koopman::ParameterType::Enum) {
        auto* c = new QComboBox(parent);
        for (const std::string& choice : p.choices)
            c->addItem(QString::fromStdString(choice));
        if (p.defaultValue.is_string())
            c->setCurrentText(QString::fromStdString(p.defaultValue.get<std::string>()));
        w = c;
    } else {
        auto* e = new QLineEdit(parent);
        if (p.defaultValue.is_string())
            e->setText(QString::fromStdString(p.defaultValue.get<std::string>()));
        w = e;
    }
    w->setToolTip(tip);
    w->setObjectName(QStringLiteral("param_") + QString::fromStdString(p.id));
    w->setProperty("kwParameter", QString::fromStdString(p.id));
    return w;
}

void connectParameterWidget(QWidget* widget, QObject* context, std::function<void()> changed) {
    if (auto* s = qobject_cast<QSpinBox*>(widget))
        QObject::connect(s, &QSpinBox::valueChanged, context, [changed](int) { changed(); });
    else if (auto* d = qobject_cast<QDoubleSpinBox*>(widget))
        QObject::connect(d, &QDoubleSpinBox::valueChanged, context, [changed](double) { changed(); });
    else if (auto* c = qobject_cast<QCheckBox*>(widget))
        QObject::connect(c, &QCheckBox::toggled, context, [changed](bool) { changed(); });
    else if (auto* b = qobject_cast<QComboBox*>(widget))
        QObject::connect(b, &QComboBox::currentIndexChanged, context, [changed](int) { changed(); });
    else if (auto* e = qobject_cast<QLineEdit*>(widget))
        QObject::connect(e, &QLineEdit::textChanged, context, [changed](const QString&) { changed(); });
}

nlohmann::json parameterWidgetValue(const QWidget* widget) {
    if (const auto* s = qobject_cast<const QSpinBox*>(widget))
        return s->value();
    if (const auto* d = qobject_cast<const QDoubleSpinBox*>(widget))
        return d->value();
    if (const auto* c = qobject_cast<const QCheckBox*>(widget))
        return c->isChecked();
    if (const auto* b = qobject_cast<const QComboBox*>(widget))
        return b->currentText().toStdString();
    if (const auto* e = qobject_cast<const QLineEdit*>(widget))
        return e->text().toStdString();
    return nullptr;
}

} // namespace kw
