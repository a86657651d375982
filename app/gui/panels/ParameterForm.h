#pragma once
/// @file ParameterForm.h
/// @brief The widgets of one plugin's parameters (one namespace: a model's or a basis's),
/// built from its metadata alone.
#include "koopman/schema/PluginMetadata.h"

#include <QWidget>

#include <map>
#include <string>
#include <vector>

class QFormLayout;

namespace kw {

/// @brief A form row per parameter of a plugin's schema. Switching plugins rebuilds the rows;
/// a value the user (or a workspace) set is carried over to the next plugin's parameter of
/// the same id when it is valid there, every other parameter starts at its default.
class ParameterForm : public QWidget {
    Q_OBJECT
public:
    explicit ParameterForm(QWidget* parent = nullptr);

    /// Rebuilds the rows for `parameters` (a plugin's metadata.parameters).
    void setParameters(const std::vector<koopman::ParameterSpec>& parameters);
    /// {"id": value, …} of every row.
    [[nodiscard]] nlohmann::json values() const;
    /// Sets the rows named in `values`; returns the ids that are not parameters here or whose
    /// value has the wrong type or lies out of bounds (those rows keep their value).
    std::vector<std::string> setValues(const nlohmann::json& values);
    /// The values set by hand (or by a workspace) so far, by id, including those of
    /// parameters the current plugin does not have: they return when a plugin that has them
    /// is chosen.
    [[nodiscard]] nlohmann::json remembered() const;
    /// Adds `values` to what is remembered (they apply at the next setParameters).
    void remember(const nlohmann::json& values);
    /// The widget of parameter `id`, or null.
    [[nodiscard]] QWidget* widget(const std::string& id) const;
    /// The parameter `id` of the current plugin, or null.
    [[nodiscard]] const koopman::ParameterSpec* parameter(const std::string& id) const;
    [[nodiscard]] const std::vector<koopman::ParameterSpec>& parameters() const {
        return parameters_;
    }

signals:
    void changed();

private:
    QFormLayout* form_;
    std::vector<koopman::ParameterSpec> parameters_;
    std::map<std::string, QWidget*> widgets_;
    std::map<std::string, nlohmann::json> chosen_; ///< values set by hand, by parameter id
};

} // namespace kw
