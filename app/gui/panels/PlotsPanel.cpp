#include "gui/panels/PlotsPanel.h"

#include "gui/panels/ElidedLabel.h"
#include "gui/plots/DegreePlot.h"
#include "gui/plots/PlotStyle.h"
#include "report/FigureSupport.h"
#include "report/NrmseBarChart.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QTabWidget>
#include <QVBoxLayout>
#include <qcustomplot.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace kw {

PlotsPanel::PlotsPanel(QWidget* parent)
    : QWidget(parent), tabs_(new QTabWidget(this)), traces_(new QCustomPlot(this)),
      modelingBars_(new QCustomPlot(this)), predictionBars_(new QCustomPlot(this)),
      degree_(new QCustomPlot(this)), role_(new QComboBox(this)),
      residual_(new QCheckBox(tr("Residual (measured − model)"), this)), cursor_(new ElidedLabel(2, this)),
      traceJob_(this) {
    traces_->setObjectName(QStringLiteral("tracePlot"));
    modelingBars_->setObjectName(QStringLiteral("modelingBars"));
    predictionBars_->setObjectName(QStringLiteral("predictionBars"));
    degree_->setObjectName(QStringLiteral("degreePlot"));
    role_->setObjectName(QStringLiteral("traceRoleCombo"));
    residual_->setObjectName(QStringLiteral("residualCheck"));
    cursor_->setObjectName(QStringLiteral("cursorReadout"));
    role_->addItem(tr("Prediction (test parts)"), int(koopman::PartRole::Test));
    role_->addItem(tr("Modeling (training parts)"), int(koopman::PartRole::Train));
    cursor_->setText(tr("Move the mouse over the traces for a read-out; drag to pan, wheel to zoom, "
                        "click a legend entry to hide its line."));
    auto* traceTab = new QWidget(this);
    auto* traceLayout = new QVBoxLayout(traceTab);
    auto* controls = new QHBoxLayout;
    controls->addWidget(new QLabel(tr("Traces on"), this));
    controls->addWidget(role_);
    controls->addWidget(residual_);
    controls->addStretch(1);
    traceLayout->addLayout(controls);
    traceLayout->addWidget(traces_, 1);
    traceLayout->addWidget(cursor_);
    tabs_->addTab(traceTab, tr("Traces"));
    tabs_->addTab(modelingBars_, tr("Modeling NRMSE"));
    tabs_->addTab(predictionBars_, tr("Prediction NRMSE"));
    tabs_->addTab(degree_, tr("NRMSE over ρ"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(tabs_);
    for (QCustomPlot* p : plots())
        setUpInteraction(p);
    connect(residual_, &QCheckBox::toggled, this, [this](bool) { drawTraces(); });
    connect(role_, &QComboBox::currentIndexChanged, this, [this](int) { startTraceJob(); });
    connect(traces_, &QCustomPlot::mouseMove, this, [this](QMouseEvent* event) {
        QCPAxisRect* rect = traces_->axisRectAt(event->pos());
        if (!rect)
            return;
        const double t = rect->axis(QCPAxis::atBottom)->pixelToCoord(event->pos().x());
        cursor_->setText(readoutAt(t, int(traces_->axisRects().indexOf(rect))));
    });
}

QList<QCustomPlot*> PlotsPanel::plots() const {
    return {traces_, modelingBars_, predictionBars_, degree_};
}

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

void PlotsPanel::showEntry(const ResultEntry& entry,
                           std::shared_ptr<const koopman::Session> session) {
    if (!entry.outcome || !entry.outcome->model) {
        // A refused or failed fit (or a row restored from a workspace) has nothing to run.
        traceJob_.cancel();
        cell_.reset();
        current_.reset();
        // A fresh, empty figure: the previous fit's title and axes must not stay over it.
        resetPlot(traces_, entry.outcome ? tr("No traces: the fit was %1")
                                               .arg(QString::fromLatin1(koopman::toString(entry.outcome->status)))
                                         : QString(), 0);
        traces_->replot();
        cursor_->setText(entry.outcome ? tr("No traces: this fit kept no model (%1).")
                                             .arg(QString::fromLatin1(koopman::toString(entry.outcome->status)))
                                       : QString());
        return;
    }
    if (entry.cell && entry.sweep) {
        cell_ = std::shared_ptr<const koopman::SweepCell>(entry.sweep, entry.cell); // no copy
    } else {
        auto cell = std::make_shared<koopman::SweepCell>();
        cell->basis = entry.outcome->config.basis;
        cell->model = entry.outcome->config.model;
        cell->degree = entry.outcome->config.degree();
        cell->delays = entry.outcome->config.delays;
        cell->baseline = entry.outcome->config.basis.empty();
        cell->outcome = *entry.outcome;
        cell_ = std::move(cell);
    }
    session_ = std::move(session);
    startTraceJob();
}

void PlotsPanel::setTraceRole(koopman::PartRole role) {
    role_->setCurrentIndex(role_->findData(int(role)));
}

koopman::PartRole PlotsPanel::traceRole() const { return koopman::PartRole(role_->currentData().toInt()); }

void PlotsPanel::startTraceJob() {
    if (!cell_ || !session_)
        return;
    // The free run is numerical work: simulate off the GUI thread, draw when it comes back
    // (the slot drops it if a newer selection or toggle was made meanwhile).
    traceJob_.start(
        [this, cell = cell_, session = session_,
         role = traceRole()](const JobContext&) -> JobSlot::Delivery {
            auto traces = std::make_shared<TraceSet>(kw::computeTraces(*cell, *session, role));
            return [this, traces]() {
                current_ = std::move(*traces);
                cursor_->clear(); // an earlier "No traces" message is stale now
                drawTraces();
                ++tracesShown_;
                emit tracesShown();
            };
        },
        [this](quint64, const QString& error) {
            current_.reset();
            traces_->clearGraphs();
            traces_->clearItems();
            traces_->replot();
            cursor_->setText(error);
            emit errorOccurred(error);
        });
}

QString PlotsPanel::readoutAt(double t, int output) const {
    if (!current_ || current_->time.isEmpty() || output < 0 || output >= int(current_->measured.size()))
        return {};
    // Nearest sample on the (sorted) time axis.
    const QVector<double>& time = current_->time;
    auto it = std::lower_bound(time.begin(), time.end(), t);
    if (it == time.end() || (it != time.begin() && t - *(it - 1) < *it - t))
        --it;
    const int k = int(it - time.begin());
    const double measured = current_->measured[std::size_t(output)][k];
    const double model = current_->predicted[std::size_t(output)][k];
    auto number = [](double v) { return std::isfinite(v) ? QString::number(v, 'g', 5) : QStringLiteral("—"); };
    const QString channel = output < int(current_->axisLabels.size()) ? current_->axisLabels[std::size_t(output)]
                                                                      : QString();
    return tr("t = %1 s   %2: measured %3, %4 %5")
        .arg(time[k], 0, 'f', 3)
        .arg(channel, number(measured), current_->modelName, number(model));
}

void PlotsPanel::drawTraces() {
    if (!current_)
        return;
    if (!residual_->isChecked()) {
        fillTracePlot(traces_, *current_);
    } else {
        TraceSet residual = *current_;
        residual.title += tr(" — residual");
        residual.modelName = tr("measured − model");
        for (std::size_t j = 0; j < residual.measured.size(); ++j)
            for (int k = 0; k < residual.measured[j].size(); ++k) {
                residual.predicted[j][k] = residual.measured[j][k] - current_->predicted[j][k];
                residual.measured[j][k] = 0.0;
            }
        fillTracePlot(traces_, residual);
    }
    traces_->replot();
}

void PlotsPanel::showSweep(const koopman::SweepResult& result) {
    const int delays = result.request.delaysFrom;
    fillNrmseBarChart(modelingBars_, result, delays, false);
    fillNrmseBarChart(predictionBars_, result, delays, true);
    modelingBars_->replot();
    predictionBars_->replot();

    fillDegreePlot(degree_, result, delays);
    degree_->replot();
}

void PlotsPanel::clear() {
    traceJob_.cancel();
    cell_.reset();
    session_.reset();
    current_.reset();
    for (QCustomPlot* p : plots()) {
        // Empty axes under no title: the old figures' titles go with their data.
        resetPlot(p, QString(), 1);
        p->legend->setVisible(false);
        p->replot();
    }
    cursor_->setText(QString());
}

} // namespace kw

namespace kw {

nlohmann::json PlotsPanel::state() const {
    return {{"tab", tabs_->currentIndex()},
            {"traces", traceRole() == koopman::PartRole::Train ? "modeling" : "prediction"},
            {"residual", residual_->isChecked()}};
}

QString PlotsPanel::setState(const nlohmann::json& s) {
    if (!s.is_object())
        return tr("plots: expected an object");
    const nlohmann::json tab = s.value("tab", nlohmann::json());
    if (!tab.is_number_integer() || tab.get<int>() < 0 || tab.get<int>() >= tabs_->count())
        return tr("plots.tab: expected 0 … %1").arg(tabs_->count() - 1);
    const std::string traces = s.value("traces", std::string());
    if (traces != "modeling" && traces != "prediction")
        return tr("plots.traces: expected \"modeling\" or \"prediction\"");
    if (!s.contains("residual") || !s["residual"].is_boolean())
        return tr("plots.residual: expected true or false");
    tabs_->setCurrentIndex(tab.get<int>());
    setTraceRole(traces == "modeling" ? koopman::PartRole::Train : koopman::PartRole::Test);
    residual_->setChecked(s["residual"].get<bool>());
    return {};
}

} // namespace kw
