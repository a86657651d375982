#pragma once
#include "koopman/data/Session.h"
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/Sweep.h"

#include <QModelIndex>
#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

class QAbstractItemModel;
class QSortFilterProxyModel;
class QStandardItem;
class QStandardItemModel;
class QTableView;

namespace kw {

/// @brief One row of the Results table: a fit (alone or a sweep cell) and what it scored.
struct ResultEntry {
    std::shared_ptr<const koopman::FitOutcome> outcome;
    std::shared_ptr<const koopman::SweepResult> sweep; ///< set for sweep cells
    const koopman::SweepCell* cell = nullptr;          ///< inside `sweep`
    std::optional<koopman::Improvement> improvement;
    /// The session the fit ran on: rows of an earlier session stay in the table, named, and
    /// draw their traces on their own session (null for rows restored from a workspace).
    std::shared_ptr<const koopman::Session> session;
    QString sessionName; ///< shown in the Session column
    QString sessionPath; ///< its source, the column's tooltip
};

/// @brief Where a result came from: the session it ran on.
struct ResultSource {
    std::shared_ptr<const koopman::Session> session;
    QString name;
    QString path;
};

/// @brief The Results dock: a sortable table of every fit — basis, model, ρ, d, dims,
/// modeling and prediction NRMSE, improvement over the SSM, status, time. A sweep cell's
/// improvement is the sweep's; a single fit is compared with the SSM of its delay count in
/// the table (the newest single SSM fit, else the last sweep's baseline).
class ResultsPanel : public QWidget {
    Q_OBJECT
public:
    enum Column { Basis, Model, Degree, Delays, BasisDim, LiftedDim, Modeling, Prediction,
                  Improvement, Status, Best, Seconds, Session, ColumnCount };
    /// Rows the table always has room for (its minimum height), however the docks are sized.
    static constexpr int kMinimumRowsShown = 8;
    /// On the Status item of a fit with health warnings (docs/health.md): how many; the item
    /// then carries a warning icon and the warnings in its tooltip.
    static constexpr int HealthWarningsRole = Qt::UserRole + 1;
    /// On every item: its value for a JSON export — a double for numbers (a nullptr QVariant
    /// where there is none), a bool for Best, else the text.
    static constexpr int ExportValueRole = Qt::UserRole + 2;
    explicit ResultsPanel(QWidget* parent = nullptr);

    /// Appends a fit's row (selected when `select`).
    void addFit(std::shared_ptr<const koopman::FitOutcome> outcome, const ResultSource& source = {},
                bool select = true);
    /// Replaces the previous sweep's rows with this sweep's cells.
    void setSweep(std::shared_ptr<const koopman::SweepResult> result, const ResultSource& source = {});
    void clear();

    [[nodiscard]] int rowCount() const;
    [[nodiscard]] const ResultEntry& entry(int modelRow) const { return entries_[std::size_t(modelRow)]; }
    [[nodiscard]] const std::vector<ResultEntry>& entries() const { return entries_; }
    /// The entry of the selected row (in the sorted view), or null; of several selected rows,
    /// the current one (the last clicked), else the topmost.
    [[nodiscard]] const ResultEntry* selected() const;
    /// Every selected row's entry, top to bottom as shown (Ctrl/Shift+click selects several
    /// to compare them).
    [[nodiscard]] std::vector<const ResultEntry*> selectedEntries() const;
    /// The row of a sweep cell of the last sweep, or -1.
    [[nodiscard]] int rowOf(const koopman::SweepCell* cell) const;
    [[nodiscard]] std::shared_ptr<const koopman::SweepResult> lastSweep() const { return sweep_; }
    /// Keeps `outcome` (the cell's scores with a refit model, CellRefitter) as the row of
    /// `cell` of `sweep`, so that selecting it again draws at once; false when the table no
    /// longer holds that sweep's row.
    bool keepRefit(const std::shared_ptr<const koopman::SweepResult>& sweep,
                   const koopman::SweepCell* cell,
                   std::shared_ptr<const koopman::FitOutcome> outcome);
    [[nodiscard]] QStandardItemModel* model() const { return model_; }
    /// The table as shown: sorted as the user sorted it (what exports write).
    [[nodiscard]] const QAbstractItemModel* shownModel() const;
    [[nodiscard]] QTableView* view() const { return view_; }
    void selectRow(int modelRow);
    /// Selects exactly these rows (model rows), the first one current.
    void selectRows(const std::vector<int>& modelRows);
    /// Selects the sweep cell with the lowest validation NRMSE among the best degrees;
    /// false when no cell of the last sweep validated.
    bool selectBestSweepCell();
    /// Tells the panels that draw the selection to draw it again: they were cleared, the
    /// selection was kept (a session reloaded with a run just recorded).
    void redrawSelection() { emit selectionChanged(); }

    /// The table as a workspace saves it: {"rows": [{"fit": fit --json, "config": …} or
    /// {"cell": i}, …], "sweep": the sweep's results.json or null, "selected": the selected
    /// row, the list of rows compared (the current one first), or null, "sort": {"column",
    /// "descending"} or null, "column_widths": the widths the user left}.
    [[nodiscard]] nlohmann::json state() const;
    /// Rebuilds the table from a state() without refitting (the rows keep no models); returns
    /// "" or a message naming the field. Rows saved without a session name get `source`'s.
    [[nodiscard]] QString setState(const nlohmann::json& state, const ResultSource& source = {});

signals:
    void selectionChanged();

private:
    [[nodiscard]] nlohmann::json selectionJson(const QModelIndexList& selected) const;
    [[nodiscard]] nlohmann::json columnWidths() const;
    void appendRow(const ResultEntry& e);
    void showImprovement(int modelRow);
    void showHealth(QStandardItem* status, const koopman::FitOutcome& o) const;
    void refreshSingleFitImprovements();
    [[nodiscard]] const koopman::FitOutcome* referenceSsm(int delays) const;

    QStandardItemModel* model_;
    QSortFilterProxyModel* proxy_;
    QTableView* view_;
    std::vector<ResultEntry> entries_;
    std::shared_ptr<const koopman::SweepResult> sweep_;
};

} // namespace kw
