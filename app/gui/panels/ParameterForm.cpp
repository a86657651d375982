#include "gui/panels/ParameterForm.h"

#include "gui/panels/ParameterWidgets.h"

#include <QFormLayout>

namespace kw {

ParameterForm::ParameterForm(QWidget* parent) : QWidget(parent), form_(new QFormLayout(this)) {
    form_->setContentsMargins(0, 0, 0, 0);
}

void ParameterForm::setParameters(const std::vector<koopman::ParameterSpec>& parameters) {
    while (form_->rowCount() > 0)
        form_->removeRow(0);
    widgets_.clear();
    parameters_ = parameters;
    for (const koopman::ParameterSpec& p : parameters_) {
        QWidget* w = makeParameterWidget(p, this);
        if (const auto it = chosen_.find(p.id); it != chosen_.end())
            setParameterWidgetValue(w, it->second); // out of this plugin's bounds: its default
        const std::string id = p.id;
        connectParameterWidget(w, this, [this, w, id] {
            chosen_[id] = parameterWidgetValue(w);
            emit changed();
        });
        widgets_[p.id] = w;
        form_->addRow(QString::fromStdString(p.id), w);
    }
    emit changed();
}

nlohmann::json ParameterForm::values() const {
    nlohmann::json v = nlohmann::json::object();
    for (const auto& [id, w] : widgets_)
        v[id] = parameterWidgetValue(w);
    return v;
}

std::vector<std::string> ParameterForm::setValues(const nlohmann::json& values) {
    std::vector<std::string> rejected;
    if (!values.is_object())
        return rejected;
    for (const auto& [id, value] : values.items()) {
        QWidget* w = widget(id);
        if (!w || !setParameterWidgetValue(w, value))
            rejected.push_back(id);
    }
    return rejected;
}

nlohmann::json ParameterForm::remembered() const {
    nlohmann::json v = nlohmann::json::object();
    for (const auto& [id, value] : chosen_)
        v[id] = value;
    return v;
}

void ParameterForm::remember(const nlohmann::json& values) {
    if (values.is_object())
        for (const auto& [id, value] : values.items())
            chosen_[id] = value;
}

QWidget* ParameterForm::widget(const std::string& id) const {
    const auto it = widgets_.find(id);
    return it == widgets_.end() ? nullptr : it->second;
}

const koopman::ParameterSpec* ParameterForm::parameter(const std::string& id) const {
    for (const koopman::ParameterSpec& p : parameters_)
        if (p.id == id)
            return &p;
    return nullptr;
}

} // namespace kw
