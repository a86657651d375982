#include "report/TracePlot.h"

#include "report/FigureSupport.h"
#include "report/SweepTables.h"

#include "koopman/Error.h"
#include "koopman/evaluation/Traces.h"

#include <qcustomplot.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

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

/// [min, max] of the finite values (nullopt when there are none).
std::optional<std::pair<double, double>> finiteRange(const QVector<double>& v) {
    std::optional<std::pair<double, double>> r;
    for (const double x : v)
        if (std::isfinite(x))
            r = r ? std::make_pair(std::min(r->first, x), std::max(r->second, x))
                  : std::make_pair(x, x);
    return r;
}

QVector<double> toQVector(const std::vector<double>& v) {
    return QVector<double>(v.begin(), v.end());
}

} // namespace

QCPRange valueRange(const QVector<double>& measured, const QVector<double>& predicted) {
    const auto m = finiteRange(measured);
    if (!m)
        return QCPRange(-1.0, 1.0);
    double span = m->second - m->first;
    if (!(span > 0.0))
        span = std::max(1.0, std::abs(m->second));
    double lo = m->first - 0.05 * span;
    double hi = m->second + 0.05 * span;
    // The model's values widen the range only as far as one measured span beyond the
    // measurement: a diverging free run would otherwise flatten the measured trace.
    if (const auto p = finiteRange(predicted)) {
        lo = std::max(std::min(lo, p->first - 0.05 * span), m->first - span);
        hi = std::min(std::max(hi, p->second + 0.05 * span), m->second + span);
    }
    return QCPRange(lo, hi);
}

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
        if (!traces.time.isEmpty())
            x->setRange(traces.time.front(), traces.time.back());
        y->setRange(valueRange(traces.measured[j], traces.predicted[j]));
        x->setLabel(j == n - 1 ? QString("time (s)") : QString());
        y->setLabel(traces.axisLabels[j]);
        if (traces.divergedAtTime) {
            auto* line = new QCPItemStraightLine(plot);
            line->setClipAxisRect(rects[j]);
            line->point1->setAxes(x, y);
            line->point2->setAxes(x, y);
            line->point1->setCoords(*traces.divergedAtTime, 0.0);
            line->point2->setCoords(*traces.divergedAtTime, 1.0);
            line->setPen(QPen(QColor(170, 0, 0), 1.0, Qt::DotLine));
            auto* text = new QCPItemText(plot);
            text->setClipAxisRect(rects[j]);
            text->position->setAxes(x, y);
            text->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
            text->position->setCoords(*traces.divergedAtTime, 0.95);
            text->setPositionAlignment(Qt::AlignLeft | Qt::AlignBottom);
            text->setPadding(QMargins(4, 0, 0, 0));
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
