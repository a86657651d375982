#include "gui/panels/ResultsPanel.h"

#include "gui/ResultsJson.h"
#include "report/SweepTables.h"

#include <QHeaderView>
#include <QItemSelectionModel>
#include <QSortFilterProxyModel>
#include <QStandardItemModel>
#include <QStringList>
#include <QStyle>
#include <QTableView>
#include <QVBoxLayout>

#include <algorithm>

namespace kw {

namespace {

// Numbers sort as numbers (Qt::UserRole), empty cells sort last.
QStandardItem* numberItem(const std::optional<double>& v, int precision = 4) {
    auto* item = new QStandardItem(v ? QString::number(*v, 'g', precision) : QStringLiteral("—"));
    item->setData(v ? *v : 1e300, Qt::UserRole);
    item->setData(v ? QVariant(*v) : QVariant::fromValue(nullptr), ResultsPanel::ExportValueRole);
    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    return item;
}

QStandardItem* textItem(const QString& s) {
    auto* item = new QStandardItem(s);
    item->setData(s, Qt::UserRole);
    item->setData(s, ResultsPanel::ExportValueRole);
    return item;
}

// NRMSE cell: the number, or the reason there is none (diverged, refused, failed).
QStandardItem* scoreItem(const koopman::PartSetScore& score, koopman::FitStatus fitStatus) {
    QStandardItem* item = numberItem(score.nrmse);
    if (!score.nrmse) {
        const koopman::FitStatus why = fitStatus != koopman::FitStatus::Ok ? fitStatus : score.status;
        if (why != koopman::FitStatus::Ok)
            item->setText(QString::fromLatin1(koopman::toString(why)));
    }
    return item;
}

// (NRMSE_SSM − NRMSE) / NRMSE_SSM as a signed percentage, the report tables' own text.
QString percentText(const std::optional<double>& v) {
    return QString::fromStdString(improvementText(v));
}

bool isBaseline(const koopman::FitOutcome& o) { return o.config.basis.empty(); }

std::optional<double> toDouble(const std::optional<std::uint64_t>& v) {
    return v ? std::optional<double>(double(*v)) : std::nullopt;
}

} // namespace

ResultsPanel::ResultsPanel(QWidget* parent)
    : QWidget(parent), model_(new QStandardItemModel(0, ColumnCount, this)),
      proxy_(new QSortFilterProxyModel(this)), view_(new QTableView(this)) {
    model_->setHorizontalHeaderLabels({tr("Basis"), tr("Model"), tr("ρ"), tr("d"), tr("N_h"), tr("N"),
                                       tr("Modeling NRMSE"), tr("Prediction NRMSE"),
                                       tr("Improvement over SSM"), tr("Status"), tr("Best"),
                                       tr("Time (s)"), tr("Session")});
    proxy_->setSourceModel(model_);
    proxy_->setSortRole(Qt::UserRole);
    view_->setObjectName(QStringLiteral("resultsTable"));
    view_->setModel(proxy_);
    // Rows stay in the order they arrived until a header is clicked (enabling sorting would
    // otherwise sort by the first column at once).
    view_->horizontalHeader()->setSortIndicator(-1, Qt::AscendingOrder);
    view_->setSortingEnabled(true);
    view_->setSelectionBehavior(QAbstractItemView::SelectRows);
    // Several rows can be selected (Ctrl/Shift+click) to compare their traces.
    view_->setSelectionMode(QAbstractItemView::ExtendedSelection);
    view_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    view_->horizontalHeader()->setStretchLastSection(true);
    // Wide enough for every header from the start ("Prediction NRMSE", not "Prediction
    // NRMSI"); each new row widens a column to its contents, never below its header.
    view_->resizeColumnsToContents();
    // Compact rows, and room for eight of them whatever size the docks were left at: on a
    // laptop screen the table shows a sweep, not one row.
    const int row = fontMetrics().height() + 8;
    view_->verticalHeader()->setMinimumSectionSize(row);
    view_->verticalHeader()->setDefaultSectionSize(row);
    view_->setMinimumHeight(view_->horizontalHeader()->sizeHint().height() + kMinimumRowsShown * row +
                            2 * view_->frameWidth() + style()->pixelMetric(QStyle::PM_ScrollBarExtent));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(view_);
    connect(view_->selectionModel(), &QItemSelectionModel::selectionChanged, this,
            &ResultsPanel::selectionChanged);
}

void ResultsPanel::showHealth(QStandardItem* status, const koopman::FitOutcome& o) const {
    // A fit that is `ok` but meaningless (docs/health.md) says so where its status is, not
    // only in a log: a warning icon, and the warnings in words as the tooltip.
    if (!o.health || o.health->warnings.empty())
        return;
    QStringList words;
    for (const std::string& w : o.health->warnings)
        words << QString::fromStdString(w);
    status->setIcon(style()->standardIcon(QStyle::SP_MessageBoxWarning));
    const QString reason = status->toolTip();
    status->setToolTip((reason.isEmpty() ? QString() : reason + QStringLiteral("\n")) +
                       words.join(QStringLiteral("\n")));
    status->setData(words.size(), HealthWarningsRole);
}

int ResultsPanel::rowCount() const { return model_->rowCount(); }

void ResultsPanel::appendRow(const ResultEntry& e) {
    const koopman::FitOutcome& o = *e.outcome;
    QList<QStandardItem*> row;
    row << textItem(QString::fromStdString(o.config.basis.empty() ? "—" : o.config.basis))
        << textItem(QString::fromStdString(o.config.model))
        << numberItem(o.config.basis.empty() ? std::nullopt : std::optional<double>(o.config.degree()))
        << numberItem(double(o.config.delays)) << numberItem(toDouble(o.dims.basisDim), 12)
        << numberItem(toDouble(o.dims.liftedDim), 12) << scoreItem(o.train, o.status)
        << scoreItem(o.test, o.status) << numberItem(std::nullopt)
        // One word in the column ("refused"); the reason, however long, in the tooltip, so
        // the column never pushes Best and Time off the screen.
        << textItem(QString::fromLatin1(koopman::toString(o.status)))
        << textItem(e.cell && e.cell->best ? QStringLiteral("★") : QString())
        << numberItem(o.fitSeconds, 3) << textItem(e.sessionName);
    row[Best]->setData(bool(e.cell && e.cell->best), ExportValueRole);
    if (!o.reason.empty())
        row[Status]->setToolTip(QString::fromLatin1(koopman::toString(o.status)) + QStringLiteral(": ") +
                                QString::fromStdString(o.reason));
    row[Session]->setToolTip(e.sessionPath);
    showHealth(row[Status], o);
    model_->appendRow(row);
    entries_.push_back(e);
    showImprovement(model_->rowCount() - 1);
}

void ResultsPanel::showImprovement(int modelRow) {
    const ResultEntry& e = entries_[std::size_t(modelRow)];
    QStandardItem* item = model_->item(modelRow, Improvement);
    const std::optional<double> test = e.improvement ? e.improvement->test : std::nullopt;
    const std::optional<double> train = e.improvement ? e.improvement->train : std::nullopt;
    item->setText(percentText(test));
    item->setData(test ? -*test : 1e300, Qt::UserRole); // ascending sort puts the largest gain first
    item->setData(test ? QVariant(100.0 * *test) : QVariant::fromValue(nullptr), ExportValueRole); // percent, as shown
    item->setToolTip(e.improvement ? tr("prediction %1, modeling %2 over the SSM with d = %3")
                                         .arg(percentText(test), percentText(train))
                                         .arg(e.outcome->config.delays)
                                   : tr("no SSM with d = %1 to compare with").arg(e.outcome->config.delays));
}

const koopman::FitOutcome* ResultsPanel::referenceSsm(int delays) const {
    // The newest single SSM fit with these delays, else the last sweep's baseline.
    for (auto it = entries_.rbegin(); it != entries_.rend(); ++it)
        if (!it->sweep && isBaseline(*it->outcome) && it->outcome->config.delays == delays &&
            it->outcome->status == koopman::FitStatus::Ok)
            return it->outcome.get();
    if (sweep_)
        if (const koopman::SweepCell* b = sweep_->baselineFor(delays))
            return &b->outcome;
    return nullptr;
}

void ResultsPanel::refreshSingleFitImprovements() {
    // Single fits have no sweep to ask: compare them with the SSM of their delay count found
    // in the table, with the formula SweepResult::improvementOf uses (METHOD.md §7).
    for (int r = 0; r < int(entries_.size()); ++r) {
        ResultEntry& e = entries_[std::size_t(r)];
        if (e.sweep || isBaseline(*e.outcome))
            continue;
        e.improvement.reset();
        if (const koopman::FitOutcome* ssm = referenceSsm(e.outcome->config.delays))
            e.improvement = koopman::improvementOverSsm(*ssm, *e.outcome);
        showImprovement(r);
    }
}

void ResultsPanel::addFit(std::shared_ptr<const koopman::FitOutcome> outcome, const ResultSource& source,
                          bool select) {
    ResultEntry e;
    e.outcome = std::move(outcome);
    e.session = source.session;
    e.sessionName = source.name;
    e.sessionPath = source.path;
    appendRow(e);
    refreshSingleFitImprovements();
    view_->resizeColumnsToContents();
    if (select)
        selectRow(model_->rowCount() - 1);
}

void ResultsPanel::setSweep(std::shared_ptr<const koopman::SweepResult> result, const ResultSource& source) {
    // Drop the previous sweep's rows, keep single fits.
    for (int r = int(entries_.size()) - 1; r >= 0; --r)
        if (entries_[std::size_t(r)].sweep) {
            model_->removeRow(r);
            entries_.erase(entries_.begin() + r);
        }
    sweep_ = result;
    for (const koopman::SweepCell& cell : result->cells) {
        ResultEntry e;
        e.sweep = result;
        e.cell = &cell;
        e.outcome = std::shared_ptr<const koopman::FitOutcome>(result, &cell.outcome);
        if (!cell.baseline)
            e.improvement = result->improvementOf(cell);
        e.session = source.session;
        e.sessionName = source.name;
        e.sessionPath = source.path;
        appendRow(e);
    }
    refreshSingleFitImprovements();
    view_->resizeColumnsToContents();
}

bool ResultsPanel::selectBestSweepCell() {
    // The best degree of every (basis, model) is marked; of those, the lowest validation
    // NRMSE — the test parts stay out of the choice, as in the report's trace figures.
    int bestRow = -1;
    for (int r = 0; r < int(entries_.size()); ++r) {
        const koopman::SweepCell* c = entries_[std::size_t(r)].cell;
        if (!c || c->baseline || !c->best || !c->outcome.model || !c->validationNrmse())
            continue;
        const koopman::SweepCell* b = bestRow < 0 ? nullptr : entries_[std::size_t(bestRow)].cell;
        if (!b || *c->validationNrmse() < *b->validationNrmse())
            bestRow = r;
    }
    if (bestRow >= 0)
        selectRow(bestRow);
    return bestRow >= 0;
}

void ResultsPanel::clear() {
    model_->removeRows(0, model_->rowCount());
    entries_.clear();
    sweep_.reset();
}

const QAbstractItemModel* ResultsPanel::shownModel() const { return proxy_; }

const ResultEntry* ResultsPanel::selected() const {
    const QItemSelectionModel* selection = view_->selectionModel();
    const QModelIndex current = selection->currentIndex();
    if (current.isValid() && selection->isRowSelected(current.row(), QModelIndex())) {
        const int source = proxy_->mapToSource(current).row();
        if (source >= 0 && source < int(entries_.size()))
            return &entries_[std::size_t(source)];
    }
    const std::vector<const ResultEntry*> all = selectedEntries();
    return all.empty() ? nullptr : all.front();
}

std::vector<const ResultEntry*> ResultsPanel::selectedEntries() const {
    QModelIndexList rows = view_->selectionModel()->selectedRows();
    std::sort(rows.begin(), rows.end(), [](const QModelIndex& a, const QModelIndex& b) { return a.row() < b.row(); });
    std::vector<const ResultEntry*> out;
    for (const QModelIndex& row : rows) {
        const int source = proxy_->mapToSource(row).row();
        if (source >= 0 && source < int(entries_.size()))
            out.push_back(&entries_[std::size_t(source)]);
    }
    return out;
}

bool ResultsPanel::keepRefit(const std::shared_ptr<const koopman::SweepResult>& sweep,
                             const koopman::SweepCell* cell,
                             std::shared_ptr<const koopman::FitOutcome> outcome) {
    for (ResultEntry& e : entries_)
        if (e.sweep == sweep && e.cell == cell) {
            e.outcome = std::move(outcome);
            return true;
        }
    return false;
}

int ResultsPanel::rowOf(const koopman::SweepCell* cell) const {
    for (int r = 0; cell && r < int(entries_.size()); ++r)
        if (entries_[std::size_t(r)].cell == cell)
            return r;
    return -1;
}

void ResultsPanel::selectRow(int modelRow) {
    const QModelIndex index = proxy_->mapFromSource(model_->index(modelRow, 0));
    view_->selectRow(index.row());
    view_->scrollTo(index); // a row picked from a bar chart may be below the fold
}

void ResultsPanel::selectRows(const std::vector<int>& modelRows) {
    QItemSelection rows;
    for (const int r : modelRows) {
        const QModelIndex index = proxy_->mapFromSource(model_->index(r, 0));
        rows.select(index, index);
    }
    QItemSelectionModel* selection = view_->selectionModel();
    if (!modelRows.empty())
        selection->setCurrentIndex(proxy_->mapFromSource(model_->index(modelRows.front(), 0)),
                                   QItemSelectionModel::NoUpdate);
    selection->select(rows, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
}

} // namespace kw

namespace kw {

// The selected rows in the model's order: a number for one row, a list when several are
// compared, null for none.
nlohmann::json ResultsPanel::selectionJson(const QModelIndexList& selected) const {
    std::vector<int> rows;
    for (const QModelIndex& index : selected)
        rows.push_back(proxy_->mapToSource(index).row());
    std::sort(rows.begin(), rows.end());
    // The current row first: it is the one the analysis tabs show, and selectRows makes the
    // first row current again.
    const QModelIndex current = view_->selectionModel()->currentIndex();
    const auto at = current.isValid()
                        ? std::find(rows.begin(), rows.end(), proxy_->mapToSource(current).row())
                        : rows.end();
    if (at != rows.end())
        std::rotate(rows.begin(), at, at + 1);
    if (rows.empty())
        return nullptr;
    return rows.size() == 1 ? nlohmann::json(rows.front()) : nlohmann::json(rows);
}

nlohmann::json ResultsPanel::state() const {
    nlohmann::json rows = nlohmann::json::array();
    for (const ResultEntry& e : entries_) {
        nlohmann::json row;
        if (e.cell && e.sweep)
            row = {{"cell", e.cell - e.sweep->cells.data()}};
        else
            row = {{"fit", e.outcome->toJson()}, {"config", e.outcome->config.toJson()}};
        row["session"] = {{"name", e.sessionName.toStdString()}, {"path", e.sessionPath.toStdString()}};
        rows.push_back(std::move(row));
    }
    const QModelIndexList selected = view_->selectionModel()->selectedRows();
    const int sortColumn = view_->horizontalHeader()->sortIndicatorSection();
    return {{"rows", std::move(rows)},
            {"sweep", sweep_ ? sweep_->toJson() : nlohmann::json(nullptr)},
            {"selected", selectionJson(selected)},
            {"sort",
             sortColumn >= 0 && sortColumn < ColumnCount
                 ? nlohmann::json{{"column", sortColumn},
                                  {"descending", view_->horizontalHeader()->sortIndicatorOrder() ==
                                                     Qt::DescendingOrder}}
                 : nlohmann::json(nullptr)},
            {"column_widths", columnWidths()}};
}

nlohmann::json ResultsPanel::columnWidths() const {
    nlohmann::json widths = nlohmann::json::array();
    for (int c = 0; c < ColumnCount; ++c)
        widths.push_back(view_->columnWidth(c));
    return widths;
}

QString ResultsPanel::setState(const nlohmann::json& s, const ResultSource& source) {
    if (!s.is_object() || !s.contains("rows") || !s["rows"].is_array())
        return tr("results.rows: expected an array");
    std::shared_ptr<const koopman::SweepResult> sweep;
    std::vector<ResultEntry> restored;
    try {
        if (s.contains("sweep") && !s["sweep"].is_null())
            sweep = std::make_shared<const koopman::SweepResult>(sweepResultFromJson(s["sweep"]));
        const nlohmann::json& rows = s["rows"];
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const nlohmann::json& row = rows[i];
            const QString where = QStringLiteral("results.rows[%1]").arg(i);
            ResultEntry e;
            if (row.contains("cell")) {
                const nlohmann::json& c = row["cell"];
                if (!sweep || !c.is_number_unsigned() ||
                    c.get<std::size_t>() >= sweep->cells.size())
                    return tr("%1.cell: no such cell in results.sweep").arg(where);
                e.sweep = sweep;
                e.cell = &sweep->cells[c.get<std::size_t>()];
                e.outcome = std::shared_ptr<const koopman::FitOutcome>(sweep, &e.cell->outcome);
                if (!e.cell->baseline)
                    e.improvement = sweep->improvementOf(*e.cell);
            } else if (row.contains("fit")) {
                koopman::FitOutcome o = fitOutcomeFromJson(row["fit"]);
                if (row.contains("config"))
                    o.config = modelConfigFromJson(row["config"]);
                e.outcome = std::make_shared<const koopman::FitOutcome>(std::move(o));
            } else {
                return tr("%1: expected \"fit\" or \"cell\"").arg(where);
            }
            // Rows keep the session they ran on; older workspaces name none: the workspace's.
            e.sessionName = source.name;
            e.sessionPath = source.path;
            if (row.contains("session")) {
                const nlohmann::json& from = row["session"];
                if (!from.is_object() || !from.value("name", nlohmann::json()).is_string())
                    return tr("%1.session.name: expected a string").arg(where);
                e.sessionName = QString::fromStdString(from["name"].get<std::string>());
                e.sessionPath = QString::fromStdString(from.value("path", std::string()));
            }
            restored.push_back(std::move(e));
        }
    } catch (const std::exception& e) {
        return QStringLiteral("results.") + QString::fromStdString(e.what());
    }
    view_->setSortingEnabled(false); // rows go in in their saved order, then the sort is applied
    clear();
    sweep_ = sweep;
    for (const ResultEntry& e : restored)
        appendRow(e);
    refreshSingleFitImprovements();
    view_->resizeColumnsToContents();
    // The widths the user left (a file without them, or with a wrong list, keeps these).
    const nlohmann::json widths = s.value("column_widths", nlohmann::json());
    if (widths.is_array() && widths.size() == std::size_t(ColumnCount))
        for (int c = 0; c < ColumnCount; ++c)
            if (widths[std::size_t(c)].is_number_integer() && widths[std::size_t(c)].get<int>() > 0)
                view_->setColumnWidth(c, std::min(widths[std::size_t(c)].get<int>(), 4000));
    const nlohmann::json sort = s.value("sort", nlohmann::json());
    if (sort.is_object() && sort.value("column", -1) >= 0 && sort.value("column", -1) < ColumnCount)
        view_->horizontalHeader()->setSortIndicator(
            sort["column"].get<int>(),
            sort.value("descending", false) ? Qt::DescendingOrder : Qt::AscendingOrder);
    else
        view_->horizontalHeader()->setSortIndicator(-1, Qt::AscendingOrder);
    view_->setSortingEnabled(true);
    // One row (a number, as version 2 first wrote it) or the rows being compared (a list).
    nlohmann::json selected = s.value("selected", nlohmann::json());
    if (!selected.is_array())
        selected = nlohmann::json::array({selected});
    std::vector<int> rowsToSelect;
    for (const nlohmann::json& r : selected)
        if (r.is_number_unsigned() && r.get<std::size_t>() < entries_.size())
            rowsToSelect.push_back(r.get<int>());
    if (rowsToSelect.empty())
        view_->clearSelection();
    else
        selectRows(rowsToSelect);
    return {};
}

} // namespace kw
