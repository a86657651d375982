#include "report/TracePlot.h"

#include "report/FigureSupport.h"
#include "report/SweepTables.h"

#include "koopman/Error.h"
#include "koopman/evaluation/Traces.h"

#include <qcustomplot.h>

namespace kw {

namespace {

QString axisLabel(const koopman::Channel& c) {
    const QString name = QString::fromStdString(c.name);
    return c.unit.empty() || c.unit == "-" ? name
                                           : QString("%1 (%2)").arg(name).arg(
                                                 QString::fromStdString(c.unit));
}

// "KLM (monomial, ρ = 3, d = 1): test NRMSE 0.081", with the modeling score on the
// training parts.
QString cellTitle(const koopman::SweepCell& cell, koopman::PartRole role) {
    QString what = QString::fromStdString(modelDisplayName(cell.model));
    if (cell.baseline)
        what += QString(" (d = %1)").arg(cell.delays);
    else
        what += QString(" (%1, \u03c1 = %2, d = %3)")
                    .arg(QString::fromStdString(cell.basis))
                    .arg(cell.degree)
                    .arg(cell.delays);
    const bool test = role == koopman::PartRole::Test;
    const QString set = test ? QString("test") : QString("modeling");
    const koopman::PartSetScore& score = test ? cell.outcome.test : cell.outcome.train;
    if (score.status == koopman::FitStatus::Ok && score.nrmse)
        return what + QString(": %1 NRMSE %2").arg(set).arg(*score.nrmse, 0, 'g', 4);
    return what + ": " + set + " " + QString::fromStdString(koopman::toString(score.status));
}

QVector<double> toQVector(const std::vector<double>& v) {
    return QVector<double>(v.begin(), v.end());
}

} // namespace

TraceSet computeTraces(const koopman::SweepCell& cell, const koopman::Session& session,
                       koopman::PartRole role) {
    const auto& outcome = cell.outcome;
    if (!outcome.model)
        throw koopman::InputError("traces: the cell " + cell.label() + " kept no fitted model");
    const koopman::OutputTraces traces =
        koopman::simulateTraces(*outcome.model, outcome.scaling, session, role);

    TraceSet out;
    out.title = cellTitle(cell, role);
    out.modelName = QString::fromStdString(modelDisplayName(cell.model));
    for (const auto& c : session.outputs)
        out.axisLabels.push_back(axisLabel(c));
    out.time = toQVector(traces.time);
    for (std::size_t j = 0; j < traces.measured.size(); ++j) {
        out.measured.push_back(toQVector(traces.measured[j]));
        out.predicted.push_back(toQVector(traces.predicted[j]));
    }
    out.diverged = traces.diverged;
    out.divergedAtTime = traces.divergedAtTime;
    return out;
}

void fillTracePlot(QCustomPlot* plot, const TraceSet& traces) {
    const int n = static_cast<int>(traces.measured.size());
    const auto rects = resetPlot(plot, traces.title, n);
    for (int j = 0; j < n; ++j) {
        QCPAxis* x = rects[j]->axis(QCPAxis::atBottom);
        QCPAxis* y = rects[j]->axis(QCPAxis::atLeft);
        auto* measured = plot->addGraph(x, y);
        measured->setName("measured");
        measured->setPen(QPen(Qt::black, 1.2));
        measured->setData(traces.time, traces.measured[j], true);
        auto* model = plot->addGraph(x, y);
        model->setName(traces.modelName);
        model->setPen(QPen(QColor(214, 39, 40), 1.2, Qt::DashLine));
        model->setData(traces.time, traces.predicted[j], true);
        if (j > 0) { // one legend entry per line kind
            measured->removeFromLegend();
            model->removeFromLegend();
        }
        measured->rescaleAxes();
        model->rescaleValueAxis(true, true);
        x->setLabel(j == n - 1 ? QString("time (s)") : QString());
        y->setLabel(traces.axisLabels[j]);
        if (traces.divergedAtTime) {
            auto* text = new QCPItemText(plot);
            text->setClipAxisRect(rects[j]);
            text->position->setAxes(x, y);
            text->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
            text->position->setCoords(*traces.divergedAtTime, 0.1);
            text->setPositionAlignment(Qt::AlignLeft | Qt::AlignTop);
            text->setText("model diverged here");
            text->setColor(QColor(170, 0, 0));
        }
    }
}

std::vector<const koopman::SweepCell*> traceCells(const koopman::SweepResult& result) {
    std::vector<const koopman::SweepCell*> out;
    for (const auto& model : koopmanModels(result)) {
        const koopman::SweepCell* best = nullptr;
        for (const auto& c : result.cells) {
            if (c.baseline || !c.best || c.model != model || !c.outcome.model)
                continue;
            if (!best || *c.validationNrmse() < *best->validationNrmse())
                best = &c;
        }
        if (best)
            out.push_back(best);
    }
    int delays = out.empty() ? result.request.delaysFrom : out.front()->delays;
    if (const auto* ssm = result.baselineFor(delays); ssm && ssm->outcome.model)
        out.push_back(ssm);
    return out;
}

} // namespace kw
