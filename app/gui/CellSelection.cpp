#include "gui/CellSelection.h"

#include "gui/CellRefitter.h"
#include "gui/panels/AnalysisPanel.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "gui/panels/TraceView.h"
#include "gui/plots/TraceFigure.h"

#include <QStringList>

namespace kw {

CellSelection::CellSelection(ResultsPanel* results, PlotsPanel* plots, AnalysisPanel* analysis,
                             SessionSource session, koopman::PluginLookup plugins,
                             QObject* parent)
    : QObject(parent), results_(results), plots_(plots), analysis_(analysis),
      session_(std::move(session)), refitter_(new CellRefitter(std::move(plugins), this)) {
    connect(results_, &ResultsPanel::selectionChanged, this, &CellSelection::follow);
    connect(plots_, &PlotsPanel::barClicked, this,
            [this](const koopman::SweepCell* cell) { selectCell(cell); });
    connect(refitter_, &CellRefitter::refitting, this,
            [this](const QString& label, int index, int count) {
                const QString of = count > 1 ? tr(" (%1 of %2)").arg(index).arg(count) : QString();
                plots_->traceView()->showNothing(
                    tr("Refitting %1…").arg(label),
                    tr("Refitting %1%2: the sweep keeps only the best cells' models; its "
                       "traces follow.")
                        .arg(label, of));
            });
    connect(refitter_, &CellRefitter::refitted, this,
            [this](const std::vector<CellRefitter::Refit>& refits) {
                bool kept = true;
                for (const CellRefitter::Refit& r : refits)
                    kept = results_->keepRefit(r.sweep, r.cell, r.outcome) && kept;
                // The rows are gone (another sweep or session): nothing of this to draw.
                if (kept)
                    follow();
            });
    connect(refitter_, &CellRefitter::failed, this, [this](const QString& message) {
        plots_->traceView()->showNothing(tr("No traces"), message);
        emit plots_->errorOccurred(message);
    });
}

bool CellSelection::selectCell(const koopman::SweepCell* cell) {
    const int row = results_->rowOf(cell);
    if (row < 0)
        return false;
    results_->selectRow(row);
    return true;
}

bool CellSelection::refitMissing() {
    const std::shared_ptr<const koopman::Session> open = session_();
    std::vector<CellRefitter::Request> missing;
    QStringList names;
    for (const ResultEntry* e : results_->selectedEntries()) {
        const auto session = e->session ? e->session : open;
        if (e->cell && e->sweep && session && CellRefitter::needsRefit(*e->cell, *e->outcome)) {
            missing.push_back({e->sweep, e->cell, session});
            names << cellDisplayName(*e->cell);
        }
    }
    if (missing.empty()) {
        refitter_->cancel(); // an older selection's refit must not draw over this one
        return false;
    }
    plots_->traceView()->showNothing(tr("Refitting %1…").arg(names.join(QStringLiteral(", "))),
                                     tr("Refitting %1: the sweep keeps only the best cells' "
                                        "models; the traces follow.")
                                         .arg(names.join(QStringLiteral(", "))));
    refitter_->refit(std::move(missing));
    return true;
}

void CellSelection::follow() {
    const std::vector<const ResultEntry*> entries = results_->selectedEntries();
    std::vector<const koopman::SweepCell*> cells;
    for (const ResultEntry* e : entries)
        cells.push_back(e->cell);
    plots_->highlightCells(cells);
    if (entries.empty()) {
        refitter_->cancel();
        return; // another session's opening cleared the views already
    }
    // A row draws on the session it ran on, which may be one opened before this one.
    const std::shared_ptr<const koopman::Session> open = session_();
    if (!refitMissing())
        plots_->showEntries(entries, open);
    const ResultEntry* current = results_->selected();
    if (const auto session = current->session ? current->session : open)
        analysis_->showEntry(*current, session);
}

} // namespace kw
