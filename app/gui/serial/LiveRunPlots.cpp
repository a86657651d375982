#include "gui/serial/LiveRunPlots.h"

#include "gui/plots/PlotStyle.h"

#include <QStringList>
#include <QVBoxLayout>
#include <qcustomplot.h>

namespace kw {

QCustomPlot* makeSerialPlot(const QString& yLabel, QWidget* parent) {
    auto* plot = new QCustomPlot(parent);
    plot->setMinimumHeight(60);
    plot->xAxis->setLabel(QObject::tr("t (s)"));
    plot->yAxis->setLabel(yLabel);
    return plot;
}

void ensureSerialGraphs(QCustomPlot* plot, int count) {
    while (plot->graphCount() < count) {
        QCPGraph* g = plot->addGraph();
        g->setPen(QPen(seriesColor(plot->graphCount() - 1), 1.5));
    }
}

// A short axis label: the unit alone fits a plot 70 px high; what it is goes in the tooltip.
QString unitLabel(const QString& what, const std::vector<koopman::protocol::ChannelLine>& list) {
    if (list.empty())
        return what;
    return QString::fromStdString(list.front().unit);
}

LiveRunPlots::LiveRunPlots(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 2, 0, 0);
    layout->setSpacing(0);
    inputs_ = makeSerialPlot(tr("duty"), this);
    inputs_->setObjectName(QStringLiteral("liveDuties"));
    inputs_->setToolTip(tr("Dashed: the planned excitation; solid: the duties the rig applied"));
    pressures_ = makeSerialPlot(tr("pressure"), this);
    pressures_->setObjectName(QStringLiteral("livePressures"));
    outputs_ = makeSerialPlot(tr("output"), this);
    outputs_->setObjectName(QStringLiteral("liveOutputs"));
    for (QCustomPlot* p : {inputs_, pressures_}) // one time axis label, at the bottom
        p->xAxis->setLabel(QString());
    layout->addWidget(inputs_, 1);
    layout->addWidget(pressures_, 1);
    layout->addWidget(outputs_, 1);
}

void LiveRunPlots::setChannels(const koopman::protocol::RigDescription& rig) {
    inputs_->yAxis->setLabel(unitLabel(tr("duty"), rig.inputs));
    pressures_->yAxis->setLabel(unitLabel(tr("pressure"), rig.pressures));
    outputs_->yAxis->setLabel(unitLabel(tr("output"), rig.outputs));
    const auto names = [](const std::vector<koopman::protocol::ChannelLine>& list) {
        QStringList n;
        for (const auto& c : list)
            n << QStringLiteral("%1 [%2]").arg(QString::fromStdString(c.name),
                                               QString::fromStdString(c.unit));
        return n.join(QStringLiteral(", "));
    };
    inputs_->setToolTip(
        tr("Duties %1 — dashed: planned, solid: applied by the rig").arg(names(rig.inputs)));
    pressures_->setToolTip(tr("Pressures %1").arg(names(rig.pressures)));
    outputs_->setToolTip(tr("Outputs %1").arg(names(rig.outputs)));
    outputNames_.clear();
    for (const auto& c : rig.outputs)
        outputNames_ << QString::fromStdString(c.name);
    resetInputs(static_cast<int>(rig.inputs.size()));
}

void LiveRunPlots::resetInputs(int channels) {
    channels_ = channels;
    inputs_->clearGraphs();
    for (int c = 0; c < channels; ++c)
        inputs_->addGraph()->setPen(QPen(seriesColor(c).lighter(140), 1.2, Qt::DashLine));
    for (int c = 0; c < channels; ++c)
        inputs_->addGraph()->setPen(QPen(seriesColor(c), 1.5));
}

void LiveRunPlots::showPlan(const koopman::Matrix& plan, double samplePeriod, bool rescale) {
    for (int c = 0; c < channels_; ++c) {
        QVector<double> t, v;
        for (koopman::Index k = 0; k < plan.rows() && c < plan.cols(); ++k) {
            t.push_back(static_cast<double>(k) * samplePeriod);
            v.push_back(plan(k, c));
        }
        inputs_->graph(c)->setData(t, v, true);
    }
    if (rescale) {
        inputs_->rescaleAxes();
        inputs_->replot();
    }
}

void LiveRunPlots::startRun() {
    for (QCustomPlot* p : {pressures_, outputs_})
        p->clearGraphs();
    oneStep_.clear(); // clearGraphs deleted them
    hStep_.clear();
    for (int c = channels_; c < inputs_->graphCount(); ++c)
        inputs_->graph(c)->data()->clear();
}

void LiveRunPlots::addSample(double t, const QVector<double>& duties,
                             const QVector<double>& pressures, const QVector<double>& outputs) {
    for (int i = 0; i < duties.size() && channels_ + i < inputs_->graphCount(); ++i)
        inputs_->graph(channels_ + i)->addData(t, duties[i]);
    const auto add = [t](QCustomPlot* plot, const QVector<double>& values) {
        ensureSerialGraphs(plot, static_cast<int>(values.size()));
        for (int i = 0; i < values.size(); ++i)
            plot->graph(i)->addData(t, values[i]);
    };
    add(pressures_, pressures);
    add(outputs_, outputs);
}

void LiveRunPlots::replot(double end) {
    for (QCustomPlot* p : {inputs_, pressures_, outputs_}) {
        p->rescaleAxes();
        if (p == outputs_ && !oneStep_.empty()) {
            // The measured outputs set the y range: a model that runs away leaves the plot
            // (visibly) instead of flattening the measurement into a line.
            const int measured = outputs_->graphCount() - 2 * static_cast<int>(oneStep_.size());
            for (int j = 0; j < measured; ++j)
                outputs_->graph(j)->rescaleValueAxis(j > 0);
            outputs_->yAxis->scaleRange(1.1);
        }
        p->xAxis->setRange(0.0, end);
        p->replot(QCustomPlot::rpQueuedReplot);
    }
}

void LiveRunPlots::removeOverlay() {
    for (auto* list : {&oneStep_, &hStep_})
        for (QCPGraph* g : *list)
            outputs_->removeGraph(g);
    oneStep_.clear();
    hStep_.clear();
    outputs_->legend->setVisible(false);
    // Back inside the axis rect, hidden, so that its row above the plot goes too.
    if (outputs_->legend->layout() == outputs_->plotLayout()) {
        outputs_->plotLayout()->take(outputs_->legend);
        outputs_->plotLayout()->simplify();
        outputs_->axisRect()->insetLayout()->addElement(outputs_->legend,
                                                        Qt::AlignTop | Qt::AlignRight);
    }
}

void LiveRunPlots::setOverlay(int horizon) {
    removeOverlay();
    overlayHorizon_ = horizon;
    outputs_->replot(QCustomPlot::rpQueuedReplot);
}

// Created with the first prediction, after the measured graphs (graphs 0 … n−1 stay the
// measured outputs): one-step dashed, h-step dotted, both darker than the measured line.
void LiveRunPlots::ensureOverlay(int outputs) {
    if (overlayHorizon_ < 1 || static_cast<int>(oneStep_.size()) == outputs)
        return;
    removeOverlay();
    ensureSerialGraphs(outputs_, outputs);
    for (int j = 0; j < outputs; ++j) {
        const QString name = j < outputNames_.size() ? outputNames_[j] : tr("y%1").arg(j + 1);
        outputs_->graph(j)->setName(name);
        QCPGraph* one = outputs_->addGraph();
        one->setPen(QPen(QColor(0xe6, 0x7e, 0x22).darker(100 + 25 * j), 1.6, Qt::DashLine));
        one->setName(tr("%1 one-step").arg(name));
        QCPGraph* ahead = outputs_->addGraph();
        ahead->setPen(QPen(QColor(0x8e, 0x44, 0xad).darker(100 + 25 * j), 1.8, Qt::DotLine));
        ahead->setName(tr("%1 %2-step").arg(name).arg(overlayHorizon_));
        oneStep_.push_back(one);
        hStep_.push_back(ahead);
    }
    // The legend is one line above the axis rect, not inside it: inside, it covered most of
    // a plot 70 px high (seen at 1366x768).
    QCPLegend* legend = outputs_->legend;
    if (legend->layout() != outputs_->plotLayout()) {
        outputs_->axisRect()->insetLayout()->take(legend);
        outputs_->plotLayout()->insertRow(0);
        outputs_->plotLayout()->addElement(0, 0, legend);
        outputs_->plotLayout()->setRowStretchFactor(0, 0.001);
        outputs_->plotLayout()->setRowSpacing(0);
    }
    QFont small = outputs_->font();
    small.setPointSizeF(small.pointSizeF() * 0.8);
    legend->setFont(small);
    legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
    legend->setWrap(3);
    legend->setBorderPen(Qt::NoPen);
    legend->setBrush(Qt::NoBrush);
    legend->setMargins(QMargins(0, 0, 0, 0));
    legend->setRowSpacing(0);
    legend->setColumnSpacing(6);
    legend->setIconSize(18, 8);
    legend->setVisible(true);
}

void LiveRunPlots::addPrediction(double t, const std::optional<koopman::Vector>& oneStep,
                                 const std::optional<koopman::Vector>& hStep) {
    const std::optional<koopman::Vector>& any = oneStep ? oneStep : hStep;
    if (overlayHorizon_ < 1 || !any)
        return;
    ensureOverlay(static_cast<int>(any->size()));
    for (std::size_t j = 0; j < oneStep_.size(); ++j) {
        if (oneStep && static_cast<koopman::Index>(j) < oneStep->size())
            oneStep_[j]->addData(t, (*oneStep)(koopman::Index(j)));
        if (hStep && static_cast<koopman::Index>(j) < hStep->size())
            hStep_[j]->addData(t, (*hStep)(koopman::Index(j)));
    }
}

} // namespace kw
