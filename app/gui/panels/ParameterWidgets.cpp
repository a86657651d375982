#include "gui/panels/ParameterWidgets.h"

#include <QCheckBox>
#include <QComboBox>
#include <QLineEdit>
#include <QLocale>
#include <QSpinBox>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>

namespace kw {

NumberSpinBox::NumberSpinBox(QWidget* parent) : QDoubleSpinBox(parent) {
    // QDoubleSpinBox rounds every value to `decimals`; the largest count keeps doubles as
    // they are, and textFromValue decides what is shown.
    setDecimals(DBL_MAX_10_EXP + DBL_DIG);
    setStepType(QAbstractSpinBox::AdaptiveDecimalStepType);
    setRange(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
}

QString NumberSpinBox::textFromValue(double value) const {
    return QString::number(value, 'g', QLocale::FloatingPointShortest);
}

double NumberSpinBox::valueFromText(const QString& text) const {
    return text.trimmed().toDouble();
}

QValidator::State NumberSpinBox::validate(QString& text, int&) const {
    const QString t = text.trimmed();
    if (t.isEmpty() || t == QLatin1String("-") || t == QLatin1String("+") ||
        t.endsWith(QLatin1Char('e'), Qt::CaseInsensitive) || t.endsWith(QLatin1String("e-")) ||
        t.endsWith(QLatin1String("e+")))
        return QValidator::Intermediate;
    bool ok = false;
    const double v = t.toDouble(&ok);
    if (!ok || !std::isfinite(v))
        return QValidator::Invalid;
    return v >= minimum() && v <= maximum() ? QValidator::Acceptable : QValidator::Intermediate;
}

QSize NumberSpinBox::sizeHint() const {
    QSize hint = QDoubleSpinBox::sizeHint();
    const int typical = fontMetrics().horizontalAdvance(QStringLiteral("-1.2345e-10")) + 40;
    hint.setWidth(std::min(hint.width(), typical));
    return hint;
}

QSize NumberSpinBox::minimumSizeHint() const {
    QSize hint = QDoubleSpinBox::minimumSizeHint();
    hint.setWidth(std::min(hint.width(), sizeHint().width()));
    return hint;
}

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
        auto* s = new NumberSpinBox(parent);
        s->setRange(p.min ? *p.min : -std::numeric_limits<double>::max(),
                    p.max ? *p.max : std::numeric_limits<double>::max());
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
        QObject::connect(d, &QDoubleSpinBox::valueChanged, context,
                         [changed](double) { changed(); });
    else if (auto* c = qobject_cast<QCheckBox*>(widget))
        QObject::connect(c, &QCheckBox::toggled, context, [changed](bool) { changed(); });
    else if (auto* b = qobject_cast<QComboBox*>(widget))
        QObject::connect(b, &QComboBox::currentIndexChanged, context,
                         [changed](int) { changed(); });
    else if (auto* e = qobject_cast<QLineEdit*>(widget))
        QObject::connect(e, &QLineEdit::textChanged, context,
                         [changed](const QString&) { changed(); });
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

bool setParameterWidgetValue(QWidget* widget, const nlohmann::json& value) {
    if (auto* s = qobject_cast<QSpinBox*>(widget)) {
        if (!value.is_number_integer() || value.get<double>() < s->minimum() ||
            value.get<double>() > s->maximum())
            return false;
        s->setValue(value.get<int>());
    } else if (auto* d = qobject_cast<QDoubleSpinBox*>(widget)) {
        if (!value.is_number() || value.get<double>() < d->minimum() ||
            value.get<double>() > d->maximum())
            return false;
        d->setValue(value.get<double>());
    } else if (auto* c = qobject_cast<QCheckBox*>(widget)) {
        if (!value.is_boolean())
            return false;
        c->setChecked(value.get<bool>());
    } else if (auto* b = qobject_cast<QComboBox*>(widget)) {
        const int i =
            value.is_string() ? b->findText(QString::fromStdString(value.get<std::string>())) : -1;
        if (i < 0)
            return false;
        b->setCurrentIndex(i);
    } else if (auto* e = qobject_cast<QLineEdit*>(widget)) {
        if (!value.is_string())
            return false;
        e->setText(QString::fromStdString(value.get<std::string>()));
    } else {
        return false;
    }
    return true;
}

} // namespace kw
