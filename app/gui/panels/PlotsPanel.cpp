#include "gui/panels/PlotsPanel.h"

#include "gui/panels/TraceView.h"
#include "gui/plots/DegreePlot.h"
#include "gui/plots/TraceFigure.h"
#include "report/FigureSupport.h"
#include "report/NrmseBarChart.h"

#include <QTabWidget>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <algorithm>
#include <cmath>

namespace kw {

namespace {

/// The entry as a sweep cell: the sweep's own cell (shared with the sweep result), or one
/// made for a single fit. Shared with the worker, like the session.
std::shared_ptr<const koopman::SweepCell> cellOf(const ResultEntry& entry) {
    if (entry.cell && entry.sweep && entry.outcome.get() == &entry.cell->outcome)
        return std::shared_ptr<const koopman::SweepCell>(entry.sweep, entry.cell); // no copy
    if (entry.cell) {
        // A refit cell (CellRefitter): the sweep's cell with the row's outcome and its model.
        auto cell = std::make_shared<koopman::SweepCell>(*entry.cell);
        cell->outcome = *entry.outcome;
        return cell;
    }
    auto cell = std::make_shared<koopman::SweepCell>();
    cell->basis = entry.outcome->config.basis;
    cell->model = entry.outcome->config.model;
    cell->degree = entry.outcome->config.degree();
    cell->delays = entry.outcome->config.delays;
    cell->baseline = entry.outcome->config.basis.empty();
    cell->outcome = *entry.outcome;
    return cell;
}

const char* kHighlight = "selectedBar";

} // namespace

PlotsPanel::PlotsPanel(QWidget* parent)
    : QWidget(parent), tabs_(new QTabWidget(this)), traceView_(new TraceView(this)),
      modelingBars_(new QCustomPlot(this)), predictionBars_(new QCustomPlot(this)),
      degree_(new QCustomPlot(this)) {
    modelingBars_->setObjectName(QStringLiteral("modelingBars"));
    predictionBars_->setObjectName(QStringLiteral("predictionBars"));
    degree_->setObjectName(QStringLiteral("degreePlot"));
    tabs_->addTab(traceView_, tr("Traces"));
    tabs_->addTab(modelingBars_, tr("Modeling NRMSE"));
    tabs_->addTab(predictionBars_, tr("Prediction NRMSE"));
    tabs_->addTab(degree_, tr("NRMSE over ρ"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(tabs_);
    for (QCustomPlot* p : plots())
        setUpInteraction(p);
    setUpBarClicks(modelingBars_);
    setUpBarClicks(predictionBars_);
    connect(traceView_, &TraceView::tracesShown, this, &PlotsPanel::tracesShown);
    connect(traceView_, &TraceView::errorOccurred, this, &PlotsPanel::errorOccurred);
}

QList<QCustomPlot*> PlotsPanel::plots() const {
    return {traceView_->plot(), modelingBars_, predictionBars_, degree_};
}

QCustomPlot* PlotsPanel::tracePlot() const { return traceView_->plot(); }

bool PlotsPanel::tracesPending() const { return traceView_->pending(); }

int PlotsPanel::tracesShownCount() const { return traceView_->shownCount(); }

const TraceSet* PlotsPanel::currentTraces() const { return traceView_->currentTraces(); }

QString PlotsPanel::readoutAt(double t, int output) const { return traceView_->readoutAt(t, output); }

void PlotsPanel::setTraceRole(koopman::PartRole role) { traceView_->setTraceRole(role); }

koopman::PartRole PlotsPanel::traceRole() const { return traceView_->traceRole(); }

void PlotsPanel::setUpInteraction(QCustomPlot* plot) {
    plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom | QCP::iSelectLegend |
                          QCP::iSelectPlottables);
    plot->setMinimumSize(320, 220);
    // A click on a legend item shows or hides its series.
    connect(plot, &QCustomPlot::legendClick, this,
            [plot](QCPLegend*, QCPAbstractLegendItem* item, QMouseEvent*) {
                if (auto* pli = qobject_cast<QCPPlottableLegendItem*>(item)) {
                    QCPAbstractPlottable* p = pli->plottable();
                    p->setVisible(!p->visible());
                    pli->setTextColor(p->visible() ? Qt::black : Qt::gray);
                    plot->replot();
                }
            });
}

void PlotsPanel::setUpBarClicks(QCustomPlot* bars) {
    // A click anywhere in a bar's column picks its cell, so a short bar or a "diverged" mark
    // is as easy to hit as a tall bar; a drag (panning) picks nothing. QCustomPlot's own
    // plottable selection is off here: it lit every bar of the basis clicked.
    bars->setInteraction(QCP::iSelectPlottables, false);
    auto pressedAt = std::make_shared<QPoint>();
    connect(bars, &QCustomPlot::mousePress, this, [pressedAt](QMouseEvent* e) { *pressedAt = e->pos(); });
    connect(bars, &QCustomPlot::mouseRelease, this, [this, bars, pressedAt](QMouseEvent* e) {
        if (!sweep_ || e->button() != Qt::LeftButton || (e->pos() - *pressedAt).manhattanLength() > 4)
            return;
        QCPAxisRect* rect = bars->axisRectAt(e->pos());
        if (!rect)
            return;
        const double key = rect->axis(QCPAxis::atBottom)->pixelToCoord(e->pos().x());
        if (const koopman::SweepCell* cell = nrmseBarCellAt(*sweep_, sweep_->request.delaysFrom, key))
            emit barClicked(cell);
    });
}

void PlotsPanel::showEntry(const ResultEntry& entry, std::shared_ptr<const koopman::Session> session) {
    showEntries({&entry}, std::move(session));
}

void PlotsPanel::showEntries(const std::vector<const ResultEntry*>& entries,
                             std::shared_ptr<const koopman::Session> fallback) {
    TraceView::CellList cells;
    std::shared_ptr<const koopman::Session> session;
    QStringList left;
    for (const ResultEntry* e : entries) {
        if (!e || !e->outcome)
            continue;
        const auto own = e->session ? e->session : fallback;
        auto cell = cellOf(*e);
        const QString name = cellDisplayName(*cell);
        if (!e->outcome->model || !own) {
            // A sweep keeps the models of its best cells and baselines only.
            left << (e->cell && e->outcome->status == koopman::FitStatus::Ok
                         ? tr("%1 (the sweep keeps the best cells' models only)").arg(name)
                         : tr("%1 kept no model").arg(name));
            continue;
        }
        // Compared traces share one measured trace: a row of another session stays out.
        if (session && own != session) {
            left << tr("%1 ran on session %2").arg(name, e->sessionName);
            continue;
        }
        session = own;
        cells.push_back(std::move(cell));
    }
    if (cells.empty()) {
        // A refused or failed fit (or a row restored from a workspace) has nothing to run.
        const ResultEntry* e = entries.empty() ? nullptr : entries.front();
        const QString status = e && e->outcome ? QString::fromLatin1(koopman::toString(e->outcome->status)) : QString();
        traceView_->showNothing(status.isEmpty() ? QString() : tr("No traces: the fit was %1").arg(status),
                                status.isEmpty() ? QString() : tr("No traces: this fit kept no model (%1).").arg(status));
        return;
    }
    const QString note = left.isEmpty() ? QString() : tr("Not compared: %1.").arg(left.join(QStringLiteral("; ")));
    traceView_->showCells(std::move(cells), std::move(session), note);
}

void PlotsPanel::showSweep(std::shared_ptr<const koopman::SweepResult> result) {
    sweep_ = std::move(result);
    highlighted_.clear();
    const int delays = sweep_->request.delaysFrom;
    fillNrmseBarChart(modelingBars_, *sweep_, delays, false);
    fillNrmseBarChart(predictionBars_, *sweep_, delays, true);
    modelingBars_->replot();
    predictionBars_->replot();

    fillDegreePlot(degree_, *sweep_, delays);
    degree_->replot();
}

void PlotsPanel::highlightCells(const std::vector<const koopman::SweepCell*>& cells) {
    highlighted_.clear();
    if (sweep_)
        for (const koopman::SweepCell* c : cells)
            if (c && c->delays == sweep_->request.delaysFrom && nrmseBarPlace(*sweep_, *c))
                highlighted_.push_back(c);
    drawHighlights(modelingBars_);
    drawHighlights(predictionBars_);
}

void PlotsPanel::drawHighlights(QCustomPlot* bars) {
    for (int i = bars->itemCount() - 1; i >= 0; --i)
        if (bars->item(i)->property(kHighlight).toBool())
            bars->removeItem(i);
    if (bars->axisRectCount() == 0)
        return;
    QCPAxisRect* rect = bars->axisRect(0);
    for (const koopman::SweepCell* c : highlighted_) {
        const auto place = nrmseBarPlace(*sweep_, *c);
        // A band behind the whole column, so the bar is found even when it is short or
        // replaced by a "diverged" mark; under the bars' layer, it hides nothing.
        auto* band = new QCPItemRect(bars);
        band->setProperty(kHighlight, true);
        band->setLayer(QStringLiteral("background"));
        band->setClipAxisRect(rect);
        for (QCPItemPosition* corner : {band->topLeft, band->bottomRight}) {
            corner->setAxes(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
            corner->setTypeY(QCPItemPosition::ptAxisRectRatio);
        }
        band->topLeft->setCoords(place->key - place->width / 2, 0.0);
        band->bottomRight->setCoords(place->key + place->width / 2, 1.0);
        band->setPen(QPen(QColor(0, 0, 0, 160), 1.0, Qt::DashLine));
        band->setBrush(QColor(255, 215, 0, 90));
    }
    bars->replot();
}

void PlotsPanel::clear() {
    traceView_->clear();
    sweep_.reset();
    highlighted_.clear();
    for (QCustomPlot* p : {modelingBars_, predictionBars_, degree_}) {
        // Empty axes under no title: the old figures' titles go with their data.
        resetPlot(p, QString(), 1);
        p->legend->setVisible(false);
        p->replot();
    }
}

} // namespace kw

namespace kw {

namespace {

const char* layoutName(TraceView::Layout layout) {
    switch (layout) {
    case TraceView::Layout::SideBySide: return "side by side";
    case TraceView::Layout::Modeling: return "modeling";
    case TraceView::Layout::Prediction: break;
    }
    return "prediction";
}

} // namespace

nlohmann::json PlotsPanel::state() const {
    return {{"tab", tabs_->currentIndex()},
            {"traces", layoutName(traceView_->layoutMode())},
            {"residual", traceView_->residual()}};
}

QString PlotsPanel::setState(const nlohmann::json& s) {
    if (!s.is_object())
        return tr("plots: expected an object");
    const nlohmann::json tab = s.value("tab", nlohmann::json());
    if (!tab.is_number_integer() || tab.get<int>() < 0 || tab.get<int>() >= tabs_->count())
        return tr("plots.tab: expected 0 … %1").arg(tabs_->count() - 1);
    const std::string traces = s.value("traces", std::string());
    std::optional<TraceView::Layout> layout;
    for (const auto l : {TraceView::Layout::SideBySide, TraceView::Layout::Modeling, TraceView::Layout::Prediction})
        if (traces == layoutName(l))
            layout = l;
    if (!layout)
        return tr("plots.traces: expected \"side by side\", \"modeling\" or \"prediction\"");
    if (!s.contains("residual") || !s["residual"].is_boolean())
        return tr("plots.residual: expected true or false");
    tabs_->setCurrentIndex(tab.get<int>());
    traceView_->setLayoutMode(*layout);
    traceView_->setResidual(s["residual"].get<bool>());
    return {};
}

} // namespace kw
