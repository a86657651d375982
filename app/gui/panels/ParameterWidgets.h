#pragma once
/// @file ParameterWidgets.h
/// @brief Widgets for a plugin's parameter schema (PluginMetadata): int → QSpinBox,
/// double → NumberSpinBox, bool → QCheckBox, enum → QComboBox, string → QLineEdit. The
/// widget's range and initial value are the parameter's bounds and default, nothing else.
#include "koopman/schema/PluginMetadata.h"

#include <QDoubleSpinBox>

#include <functional>

class QWidget;
class QObject;

namespace kw {

/// @brief A double spin box that shows and accepts any double in its range ("1e-08",
/// "0.35"), shortest round-trip text, no rounding: a ridge of 1e-9 survives a workspace.
class NumberSpinBox : public QDoubleSpinBox {
    Q_OBJECT
public:
    explicit NumberSpinBox(QWidget* parent = nullptr);
    [[nodiscard]] QString textFromValue(double value) const override;
    [[nodiscard]] double valueFromText(const QString& text) const override;
    QValidator::State validate(QString& text, int& pos) const override;
    /// As wide as a typical value ("-1.2345e-10"), not as the text of ±DBL_MAX: an
    /// unbounded parameter must not widen the dock past the screen.
    [[nodiscard]] QSize sizeHint() const override;
    [[nodiscard]] QSize minimumSizeHint() const override;
};

[[nodiscard]] QWidget* makeParameterWidget(const koopman::ParameterSpec& parameter,
                                           QWidget* parent);
/// Calls `changed` whenever the widget's value changes.
void connectParameterWidget(QWidget* widget, QObject* context, std::function<void()> changed);
/// The widget's value as JSON (number, bool or string).
[[nodiscard]] nlohmann::json parameterWidgetValue(const QWidget* widget);
/// Sets the widget's value from JSON; false when the value has the wrong type or lies
/// outside the widget's range or choices (the widget is left as it was).
bool setParameterWidgetValue(QWidget* widget, const nlohmann::json& value);

} // namespace kw
