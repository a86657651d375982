#include "gui/FittedModelLink.h"

#include "gui/panels/ResultsPanel.h"
#include "gui/serial/SerialPanel.h"
#include "koopman/evaluation/SavedModel.h"

namespace kw {

FittedModelLink::FittedModelLink(ResultsPanel* results, SerialPanel* serial,
                                 koopman::PluginLookup plugins, QObject* parent)
    : QObject(parent), results_(results), serial_(serial), plugins_(std::move(plugins)) {
    connect(results_, &ResultsPanel::selectionChanged, this, &FittedModelLink::follow);
    follow();
}

void FittedModelLink::follow() {
    const ResultEntry* e = results_->selected();
    if (!e || !e->outcome || !e->outcome->model || !e->session) {
        serial_->offerFittedModel(QString(), nullptr);
        return;
    }
    const koopman::ModelConfig& c = e->outcome->config;
    const QString label = tr("Selected fit: %1 %2 ρ=%3 d=%4")
                              .arg(QString::fromStdString(c.model), QString::fromStdString(c.basis))
                              .arg(c.degree())
                              .arg(c.delays);
    // Made only when chosen, through MODEL.json's own writer and reader: the overlay gets
    // exactly what saving the fit would give, and a model object of its own for its thread.
    serial_->offerFittedModel(
        label, [outcome = e->outcome, session = e->session, plugins = plugins_] {
            return koopman::loadSavedModel(koopman::savedModelJson(*outcome, *session), plugins);
        });
}

} // namespace kw
