#pragma once
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/Sweep.h"

#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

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
};

/// @brief The Results dock: a sortable table of every fit — basis, model, ρ, d, dims,
/// modeling and prediction NRMSE, improvement over the SSM, status, time. A sweep cell's
/// improvement is the sweep's; a single fit is compared with the SSM of its delay count in
/// the table (the newest single SSM fit, else the last sweep's baseline).
class ResultsPanel : public QWidget {
    Q_OBJECT
public:
    enum Column { Basis, Model, Degree, Delays, BasisDim, LiftedDim, Modeling, Prediction,
                  Improvement, Status, Best, Seconds, ColumnCount };
    /// On the Status item of a fit with health warnings (docs/health.md): how many; the item
    /// then carries a warning icon and the warnings in its tooltip.
    static constexpr int HealthWarningsRole = Qt::UserRole + 1;
    explicit ResultsPanel(QWidget* parent = nullptr);

    void addFit(std::shared_ptr<const koopman::FitOutcome> outcome);
    /// Replaces the previous sweep's rows with this sweep's cells.
    void setSweep(std::shared_ptr<const koopman::SweepResult> result);
    void clear();

    [[nodiscard]] int rowCount() const;
    [[nodiscard]] const ResultEntry& entry(int modelRow) const { return entries_[std::size_t(modelRow)]; }
    [[nodiscard]] const std::vector<ResultEntry>& entries() const { return entries_; }
    /// The entry of the selected row (in the sorted view), or null.
    [[nodiscard]] const ResultEntry* selected() const;
    [[nodiscard]] std::shared_ptr<const koopman::SweepResult> lastSweep() const { return sweep_; }
    [[nodiscard]] QStandardItemModel* model() const { return model_; }
    [[nodiscard]] QTableView* view() const { return view_; }
    void selectRow(int modelRow);
    /// Selects the sweep cell with the lowest validation NRMSE among the best degrees;
    /// false when no cell of the last sweep validated.
    bool selectBestSweepCell();

    /// The table as a workspace saves it: {"rows": [{"fit": fit --json, "config": …} or
    /// {"cell": i}, …], "sweep": the sweep's results.json or null, "selected": the selected
    /// row or null, "sort": {"column", "descending"} or null}.
    [[nodiscard]] nlohmann::json state() const;
    /// Rebuilds the table from a state() without refitting (the rows keep no models); returns
    /// "" or a message naming the field.
    [[nodiscard]] QString setState(const nlohmann::json& state);

signals:
    void selectionChanged();

private:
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
