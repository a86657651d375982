#pragma once
#include "koopman/evaluation/FitRunner.h"

#include <QObject>

#include <functional>
#include <memory>

namespace koopman {
struct Session;
struct SweepCell;
} // namespace koopman

namespace kw {

class AnalysisPanel;
class CellRefitter;
class PlotsPanel;
class ResultsPanel;

/// @brief One selection of cells for the whole window. The Results table's selected rows are
/// the selection; whoever picks a cell — a row clicked, a bar of a bar chart clicked — goes
/// through the table, and every view follows it: the traces (one cell side by side, two or
/// more overlaid), the analysis tabs (the current row) and the bar charts' highlight.
/// A selected sweep cell whose model the sweep did not keep is refit first (CellRefitter,
/// off the GUI thread; "Refitting …" shows meanwhile), its model kept with its row.
class CellSelection : public QObject {
    Q_OBJECT
public:
    /// `session` gives the open session to rows that name none (restored from a workspace).
    using SessionSource = std::function<std::shared_ptr<const koopman::Session>()>;
    CellSelection(ResultsPanel* results, PlotsPanel* plots, AnalysisPanel* analysis,
                  SessionSource session, koopman::PluginLookup plugins,
                  QObject* parent = nullptr);

    /// Selects the row of a sweep cell of the last sweep; false when it has none.
    bool selectCell(const koopman::SweepCell* cell);
    /// The refitter of the cells the sweep kept no model of (tests wait on it).
    [[nodiscard]] CellRefitter* refitter() const { return refitter_; }

private:
    void follow();
    /// Starts refitting the selected cells that kept no model; false when none needs it.
    bool refitMissing();

    ResultsPanel* results_;
    PlotsPanel* plots_;
    AnalysisPanel* analysis_;
    SessionSource session_;
    CellRefitter* refitter_;
};

} // namespace kw
