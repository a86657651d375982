#pragma once
#include <QObject>

#include <functional>
#include <memory>

namespace koopman {
struct Session;
struct SweepCell;
} // namespace koopman

namespace kw {

class AnalysisPanel;
class PlotsPanel;
class ResultsPanel;

/// @brief One selection of cells for the whole window. The Results table's selected rows are
/// the selection; whoever picks a cell — a row clicked, a bar of a bar chart clicked — goes
/// through the table, and every view follows it: the traces (one cell side by side, two or
/// more overlaid), the analysis tabs (the current row) and the bar charts' highlight.
class CellSelection : public QObject {
    Q_OBJECT
public:
    /// `session` gives the open session to rows that name none (restored from a workspace).
    using SessionSource = std::function<std::shared_ptr<const koopman::Session>()>;
    CellSelection(ResultsPanel* results, PlotsPanel* plots, AnalysisPanel* analysis,
                  SessionSource session, QObject* parent = nullptr);

    /// Selects the row of a sweep cell of the last sweep; false when it has none.
    bool selectCell(const koopman::SweepCell* cell);

private:
    void follow();

    ResultsPanel* results_;
    PlotsPanel* plots_;
    AnalysisPanel* analysis_;
    SessionSource session_;
};

} // namespace kw
