#include "report/RidgePathPlot.h"

#include "report/FigureSupport.h"
#include "report/SweepTables.h"

#include <qcustomplot.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace kw {

namespace {

QColor lineColor(std::size_t i) {
    static const QColor colors[] = {
        QColor(31, 119, 180),  QColor(255, 127, 14), QColor(44, 160, 44),   QColor(214, 39, 40),
        QColor(148, 103, 189), QColor(140, 86, 75),  QColor(227, 119, 194), QColor(127, 127, 127)};
    return colors[i % 8];
}

/// Where λ sits on the log axis: itself, or one decade below the smallest positive λ for 0.
double axisKey(double ridge, double zeroKey) {
    return ridge > 0.0 ? ridge : zeroKey;
}

} // namespace

std::vector<RidgePathPoint> ridgePath(const koopman::SweepResult& result, const std::string& basis,
                                      const std::string& model, int delays) {
    std::vector<RidgePathPoint> path;
    const koopman::SweepCell* best = result.bestOf(basis, model, delays);
    if (!best || result.request.ridges.empty())
        return path;
    for (const koopman::SweepCell& c : result.cells)
        if (!c.baseline && c.basis == basis && c.model == model && c.delays == delays &&
            c.degree == best->degree)
            path.push_back({c.ridge, c.validationNrmse()});
    std::sort(path.begin(), path.end(),
              [](const RidgePathPoint& a, const RidgePathPoint& b) { return a.ridge < b.ridge; });
    return path;
}

void fillRidgePathPlot(QCustomPlot* plot, const koopman::SweepResult& result, int delays) {
    const auto models = koopmanModels(result);
    const auto rects = resetPlot(
        plot,
        QString("Validation NRMSE against the ridge λ at the best degree (d = %1)").arg(delays),
        std::max<int>(1, int(models.size())));

    double smallest = std::numeric_limits<double>::infinity();
    double largest = 0.0;
    for (const double r : result.request.ridges)
        if (r > 0.0) {
            smallest = std::min(smallest, r);
            largest = std::max(largest, r);
        }
    if (!std::isfinite(smallest)) { // only λ = 0 swept
        smallest = 1.0;
        largest = 1.0;
    }
    const double zeroKey = smallest / 10.0;

    for (std::size_t m = 0; m < models.size(); ++m) {
        QCPAxisRect* rect = rects[m];
        QCPAxis* x = rect->axis(QCPAxis::atBottom);
        QCPAxis* y = rect->axis(QCPAxis::atLeft);
        x->setScaleType(QCPAxis::stLogarithmic);
        auto ticker = QSharedPointer<QCPAxisTickerText>::create();
        for (const double r : result.request.ridges)
            ticker->addTick(axisKey(r, zeroKey),
                            r > 0.0 ? QString::number(r, 'g', 3) : QStringLiteral("0"));
        x->setTicker(ticker);
        x->setRange(zeroKey / 2.0, largest * 2.0);
        x->setLabel(m + 1 == models.size() ? QStringLiteral("ridge λ") : QString());
        y->setScaleType(QCPAxis::stLogarithmic);
        y->setTicker(QSharedPointer<QCPAxisTickerLog>::create());
        y->setNumberFormat("eb");
        y->setNumberPrecision(0);
        y->setLabel(QString::fromStdString(modelDisplayName(models[m])) +
                    QStringLiteral(" validation NRMSE"));

        double low = std::numeric_limits<double>::infinity(), high = 0.0;
        for (std::size_t b = 0; b < result.request.bases.size(); ++b) {
            const std::string& basis = result.request.bases[b];
            auto* graph = plot->addGraph(x, y);
            const koopman::SweepCell* best = result.bestOf(basis, models[m], delays);
            graph->setName(
                best ? QString("%1 (ρ = %2)").arg(QString::fromStdString(basis)).arg(best->degree)
                     : QString("%1 (no degree validated)").arg(QString::fromStdString(basis)));
            graph->setPen(QPen(lineColor(b), 1.8));
            graph->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, 6));
            if (m != 0)
                graph->removeFromLegend(); // one legend, in the first panel
            for (const RidgePathPoint& p : ridgePath(result, basis, models[m], delays)) {
                // A fit without an NRMSE leaves a gap in its line, never a NaN point.
                if (!p.nrmse || !(*p.nrmse > 0.0)) {
                    graph->addData(axisKey(p.ridge, zeroKey),
                                   std::numeric_limits<double>::quiet_NaN());
                    continue;
                }
                graph->addData(axisKey(p.ridge, zeroKey), *p.nrmse);
                low = std::min(low, *p.nrmse);
                high = std::max(high, *p.nrmse);
            }
        }
        if (std::isfinite(low))
            y->setRange(low / 2.0, high * 2.0);
        else
            y->setRange(1e-3, 1.0);
    }
}

} // namespace kw
