#pragma once
/// @file ParameterWidgets.h
/// @brief Widgets for a plugin's parameter schema (PluginMetadata): int → QSpinBox,
/// double → QDoubleSpinBox, bool → QCheckBox, enum → QComboBox, string → QLineEdit.
#include "koopman/schema/PluginMetadata.h"

#include <functional>

class QWidget;
class QObject;

namespace kw {

[[nodiscard]] QWidget* makeParameterWidget(const koopman::ParameterSpec& parameter,
                                           QWidget* parent);
/// Calls `changed` whenever the widget's value changes.
void connectParameterWidget(QWidget* widget, QObject* context, std::function<void()> changed);
/// The widget's value as JSON (number, bool or string).
[[nodiscard]] nlohmann::json parameterWidgetValue(const QWidget* widget);

} // namespace kw
