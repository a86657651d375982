#include "gui/serial/ControlPlot.h"

#include "gui/plots/PlotStyle.h"
#include "gui/serial/LiveRunPlots.h"

#include <QVBoxLayout>
#include <qcustomplot.h>

#include <algorithm>

namespace kw {

ControlPlot::ControlPlot(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    plot_ = makeSerialPlot(tr("output"), this);
    plot_->setObjectName(QStringLiteral("controlPlot"));
    plot_->setMinimumHeight(70);
    plot_->setToolTip(tr("Dashed: the reference; solid: the measured output; dotted: the "
                         "model's prediction over the horizon, from the current sample"));
    // The legend in a row of its own above the axes: inside them it would hide the data of a
    // plot 70 px high.
    plot_->legend->setVisible(true);
    plot_->legend->setFont(QFont(font().family(), std::max(6, font().pointSize() - 2)));
    plot_->legend->setFillOrder(QCPLegend::foColumnsFirst);
    plot_->legend->setWrap(3);
    plot_->legend->setRowSpacing(0);
    plot_->legend->setColumnSpacing(6);
    plot_->legend->setMargins(QMargins(2, 0, 2, 0));
    plot_->legend->setBorderPen(Qt::NoPen);
    plot_->plotLayout()->insertRow(0);
    plot_->plotLayout()->addElement(0, 0, plot_->legend);
    plot_->plotLayout()->setRowStretchFactor(0, 0.001);
    plot_->plotLayout()->setRowSpacing(0);
    layout->addWidget(plot_);
    // Samples arrive at the rig's rate (faster with a sped-up virtual rig): draw at 10 Hz.
    replot_.setInterval(100);
    connect(&replot_, &QTimer::timeout, this, &ControlPlot::replotNow);
}

void ControlPlot::startRun(const QStringList& names, const QString& unit,
                           const koopman::Matrix& reference, double ts, koopman::Index samples) {
    plot_->clearGraphs();
    reference_.clear();
    measured_.clear();
    predicted_.clear();
    ts_ = ts;
    end_ = std::max(ts, static_cast<double>(samples) * ts);
    plot_->yAxis->setLabel(names.size() == 1 ? QStringLiteral("%1 (%2)").arg(names[0], unit)
                                             : unit.isEmpty() ? tr("output") : unit);
    for (int j = 0; j < names.size(); ++j) {
        const QColor colour = seriesColor(j);
        // One output: the axis says which; several: each graph names its output.
        const QString prefix = names.size() == 1 ? QString() : names[j] + QLatin1Char(' ');
        QCPGraph* r = plot_->addGraph();
        r->setName(prefix + tr("reference"));
        r->setPen(QPen(colour.lighter(130), 1.2, Qt::DashLine));
        QVector<double> t, v;
        for (koopman::Index k = 0; k < samples && reference.rows() > 0; ++k) {
            t.push_back(static_cast<double>(k) * ts);
            v.push_back(reference(std::min(k, reference.rows() - 1), j));
        }
        r->setData(t, v, true);
        QCPGraph* m = plot_->addGraph();
        m->setName(prefix + tr("measured"));
        m->setPen(QPen(colour, 1.6));
        QCPGraph* p = plot_->addGraph();
        p->setName(prefix + tr("predicted"));
        // Another series colour: it lies on the reference when the model tracks well.
        p->setPen(QPen(seriesColor(j + int(names.size())), 2.4, Qt::DotLine));
        reference_.push_back(r);
        measured_.push_back(m);
        predicted_.push_back(p);
    }
    plot_->rescaleAxes();
    plot_->xAxis->setRange(0.0, end_);
    plot_->replot();
    replot_.start();
}

void ControlPlot::addMeasured(double t, const QVector<double>& outputs) {
    for (std::size_t j = 0; j < measured_.size() && int(j) < outputs.size(); ++j)
        measured_[j]->addData(t, outputs[int(j)]);
    dirty();
}

void ControlPlot::showPrediction(koopman::Index first, const koopman::Matrix& outputs) {
    for (std::size_t j = 0; j < predicted_.size() && koopman::Index(j) < outputs.cols(); ++j) {
        QVector<double> t, v;
        for (koopman::Index i = 0; i < outputs.rows(); ++i) {
            t.push_back(static_cast<double>(first + i) * ts_);
            v.push_back(outputs(i, koopman::Index(j)));
        }
        predicted_[j]->setData(t, v, true);
    }
    dirty();
}

void ControlPlot::dirty() {
    dirty_ = true;
}

void ControlPlot::replotNow() {
    if (!dirty_)
        return;
    dirty_ = false;
    // The reference sets the y range; measured and predicted values widen it, never x.
    plot_->yAxis->rescale(true);
    plot_->yAxis->scaleRange(1.08, plot_->yAxis->range().center());
    plot_->xAxis->setRange(0.0, end_);
    plot_->replot(QCustomPlot::rpQueuedReplot);
}

} // namespace kw
