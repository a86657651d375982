#include "gui/CellSelection.h"

#include "gui/panels/AnalysisPanel.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"

namespace kw {

CellSelection::CellSelection(ResultsPanel* results, PlotsPanel* plots, AnalysisPanel* analysis,
                             SessionSource session, QObject* parent)
    : QObject(parent), results_(results), plots_(plots), analysis_(analysis),
      session_(std::move(session)) {
    connect(results_, &ResultsPanel::selectionChanged, this, &CellSelection::follow);
    connect(plots_, &PlotsPanel::barClicked, this,
            [this](const koopman::SweepCell* cell) { selectCell(cell); });
}

bool CellSelection::selectCell(const koopman::SweepCell* cell) {
    const int row = results_->rowOf(cell);
    if (row < 0)
        return false;
    results_->selectRow(row);
    return true;
}

void CellSelection::follow() {
    const std::vector<const ResultEntry*> entries = results_->selectedEntries();
    std::vector<const koopman::SweepCell*> cells;
    for (const ResultEntry* e : entries)
        cells.push_back(e->cell);
    plots_->highlightCells(cells);
    if (entries.empty())
        return; // another session's opening cleared the views already
    // A row draws on the session it ran on, which may be one opened before this one.
    const std::shared_ptr<const koopman::Session> open = session_();
    plots_->showEntries(entries, open);
    const ResultEntry* current = results_->selected();
    if (const auto session = current->session ? current->session : open)
        analysis_->showEntry(*current, session);
}

} // namespace kw
