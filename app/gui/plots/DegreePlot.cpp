#include "gui/plots/DegreePlot.h"

#include "gui/plots/PlotStyle.h"
#include "report/FigureSupport.h"
#include "report/SweepTables.h"

#include "koopman/evaluation/Sweep.h"

#include <qcustomplot.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace kw {

namespace {

/// The index of `value` in `order`, appended when new (first-seen order, stable per sweep).
int indexOf(std::vector<std::string>& order, const std::string& value) {
    const auto it = std::find(order.begin(), order.end(), value);
    if (it != order.end())
        return int(it - order.begin());
    order.push_back(value);
    return int(order.size()) - 1;
}

Qt::PenStyle modelPen(int model) {
    static const Qt::PenStyle styles[] = {Qt::SolidLine, Qt::DashLine, Qt::DotLine,
                                          Qt::DashDotLine};
    return styles[model % 4];
}

QCPScatterStyle::ScatterShape modelMarker(int model) {
    static const QCPScatterStyle::ScatterShape shapes[] = {
        QCPScatterStyle::ssCircle, QCPScatterStyle::ssSquare, QCPScatterStyle::ssTriangle,
        QCPScatterStyle::ssDiamond};
    return shapes[model % 4];
}

} // namespace

void fillDegreePlot(QCustomPlot* plot, const koopman::SweepResult& result, int delays) {
    const auto rects = resetPlot(plot, QObject::tr("Prediction NRMSE over the degree ρ"), 1);
    QCPAxis* x = rects[0]->axis(QCPAxis::atBottom);
    QCPAxis* y = rects[0]->axis(QCPAxis::atLeft);
    plot->legend->setWrap(5); // before the entries: a grid wraps only what is added after

    std::vector<std::string> bases;
    std::vector<std::string> models;
    std::map<std::pair<int, int>, std::pair<QVector<double>, QVector<double>>> lines;
    double lo = 0.0;
    double hi = 0.0;
    for (const koopman::SweepCell& c : result.cells) {
        if (c.baseline || c.delays != delays || !c.outcome.test.nrmse)
            continue;
        const double v = *c.outcome.test.nrmse;
        if (!(v > 0.0) || !std::isfinite(v))
            continue; // a log axis has no place for 0
        auto& line = lines[{indexOf(models, c.model), indexOf(bases, c.basis)}];
        line.first << c.degree;
        line.second << v;
        lo = lo > 0.0 ? std::min(lo, v) : v;
        hi = std::max(hi, v);
    }
    for (const auto& [key, line] : lines) {
        const auto [model, basis] = key;
        auto* graph = plot->addGraph(x, y);
        graph->setData(line.first, line.second);
        // "monomial KLM": short enough for five entries a row in a laptop-sized panel.
        graph->setName(QString::fromStdString(bases[std::size_t(basis)] + " " +
                                              modelDisplayName(models[std::size_t(model)])));
        const QColor colour = seriesColor(basis);
        graph->setPen(QPen(colour, 1.6, modelPen(model)));
        graph->setScatterStyle(QCPScatterStyle(modelMarker(model), colour, 7));
    }

    x->setLabel(QObject::tr("degree ρ"));
    auto ticks = QSharedPointer<QCPAxisTickerFixed>::create();
    ticks->setTickStep(1.0);
    ticks->setScaleStrategy(QCPAxisTickerFixed::ssMultiples);
    x->setTicker(ticks);
    x->setNumberFormat(QStringLiteral("f"));
    x->setNumberPrecision(0);
    x->setRange(result.request.degreeFrom - 0.5, result.request.degreeTo + 0.5);

    y->setLabel(QObject::tr("prediction NRMSE (log scale)"));
    y->setScaleType(QCPAxis::stLogarithmic);
    y->setTicker(QSharedPointer<QCPAxisTickerLog>::create());
    y->setNumberFormat(QStringLiteral("gb"));
    if (hi > 0.0)
        y->setRange(lo / 1.5, hi * 1.5);
    else
        y->setRange(1e-3, 1.0);
}

} // namespace kw
