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
        p->xAxis->setRange(0.0, end);
        p->replot(QCustomPlot::rpQueuedReplot);
    }
}

} // namespace kw
