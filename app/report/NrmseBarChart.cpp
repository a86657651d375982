#include "report/NrmseBarChart.h"

#include "report/FigureSupport.h"
#include "report/SweepTables.h"

#include <qcustomplot.h>

#include <cmath>
#include <limits>

#include <algorithm>

namespace kw {

namespace {

/// Distinguishable fills for up to eight bases (then they repeat).
QColor barColor(std::size_t i) {
    static const QColor colors[] = {QColor(31, 119, 180), QColor(255, 127, 14),
                                    QColor(44, 160, 44),  QColor(214, 39, 40),
                                    QColor(148, 103, 189), QColor(140, 86, 75),
                                    QColor(227, 119, 194), QColor(127, 127, 127)};
    return colors[i % 8];
}

// The grouped layout: model m's group is centred on m + 1, its bars share kGroupWidth.
constexpr double kGroupWidth = 0.8;

double barWidthFor(std::size_t bases) {
    return bases == 0 ? kGroupWidth : kGroupWidth / double(bases);
}

double barKey(std::size_t model, std::size_t basis, std::size_t bases) {
    return double(model + 1) - kGroupWidth / 2 + barWidthFor(bases) * (double(basis) + 0.5);
}

const koopman::PartSetScore& scoreOf(const koopman::SweepCell& c, bool prediction) {
    return prediction ? c.outcome.test : c.outcome.train;
}

} // namespace

void fillNrmseBarChart(QCustomPlot* plot, const koopman::SweepResult& result, int delays,
                       bool prediction) {
    QCPAxisRect* rect =
        resetPlot(plot,
                  QString("%1 NRMSE at the best degree (d = %2)")
                      .arg(prediction ? "Prediction (test parts)" : "Modeling (training parts)")
                      .arg(delays),
                  1)
            .front();
    QCPAxis* x = rect->axis(QCPAxis::atBottom);
    QCPAxis* y = rect->axis(QCPAxis::atLeft);

    const auto models = koopmanModels(result);
    const auto& bases = result.request.bases;
    const double barWidth = barWidthFor(bases.size());
    double top = 0.0;
    double bottom = std::numeric_limits<double>::infinity(); // smallest positive NRMSE
    std::vector<QCPBars*> allBars;
    struct Mark { double key; QString text; };
    std::vector<Mark> marks;

    for (std::size_t b = 0; b < bases.size(); ++b) {
        auto* bars = new QCPBars(x, y);
        bars->setName(QString::fromStdString(bases[b]));
        bars->setWidth(barWidth);
        bars->setPen(QPen(barColor(b).darker(130)));
        bars->setBrush(barColor(b));
        allBars.push_back(bars);
        for (std::size_t m = 0; m < models.size(); ++m) {
            const double key = barKey(m, b, bases.size());
            const koopman::SweepCell* cell = result.bestOf(bases[b], models[m], delays);
            if (!cell) {
                marks.push_back({key, "no degree validated"});
                continue;
            }
            const auto& score = scoreOf(*cell, prediction);
            if (score.nrmse && score.status == koopman::FitStatus::Ok) {
                bars->addData(key, *score.nrmse);
                top = std::max(top, *score.nrmse);
                if (*score.nrmse > 0.0)
                    bottom = std::min(bottom, *score.nrmse);
            } else {
                marks.push_back({key, QString::fromStdString(
                                          nrmseText(score, cell->outcome.status))});
            }
        }
    }

    const koopman::SweepCell* ssm = result.baselineFor(delays);
    std::optional<double> ssmValue;
    if (ssm) {
        const auto& score = scoreOf(*ssm, prediction);
        if (score.nrmse && score.status == koopman::FitStatus::Ok)
            ssmValue = score.nrmse;
        if (ssmValue) {
            top = std::max(top, *ssmValue);
            if (*ssmValue > 0.0)
                bottom = std::min(bottom, *ssmValue);
        }
    }
    if (top <= 0.0)
        top = 1.0;
    // NRMSE of one sweep can span orders of magnitude (a barely stable KBM next to a KNM a
    // hundred times better): a linear axis would flatten every good bar to nothing, so such
    // a chart gets a logarithmic axis whose bars grow from below the smallest value.
    const bool logarithmic = std::isfinite(bottom) && top / bottom > 50.0;
    double markHeight = top * 0.02;
    if (logarithmic) {
        const double floor = std::pow(10.0, std::floor(std::log10(bottom)) - 0.3);
        y->setScaleType(QCPAxis::stLogarithmic);
        y->setTicker(QSharedPointer<QCPAxisTickerLog>::create());
        y->setNumberFormat("eb");
        y->setNumberPrecision(0);
        y->setRange(floor, top * 3.0);
        for (QCPBars* bars : allBars)
            bars->setBaseValue(floor);
        markHeight = floor * 1.3;
        top = top * 2.0;
    } else {
        y->setScaleType(QCPAxis::stLinear);
        y->setTicker(QSharedPointer<QCPAxisTicker>::create());
        y->setNumberFormat("gbd");
        y->setNumberPrecision(6);
        y->setRange(0.0, top * 1.25);
    }
    x->setRange(0.3, double(models.size()) + 0.7);
    y->setLabel(logarithmic ? "NRMSE (log scale)" : "NRMSE");
    x->setLabel("model");

    auto ticker = QSharedPointer<QCPAxisTickerText>::create();
    for (std::size_t m = 0; m < models.size(); ++m)
        ticker->addTick(double(m + 1), QString::fromStdString(modelDisplayName(models[m])));
    x->setTicker(ticker);

    for (const auto& mark : marks) {
        auto* text = new QCPItemText(plot);
        text->setClipAxisRect(rect);
        text->position->setAxes(x, y);
        text->position->setCoords(mark.key, markHeight);
        text->setPositionAlignment(Qt::AlignLeft | Qt::AlignVCenter);
        text->setRotation(-90);
        text->setText(mark.text);
        text->setColor(QColor(170, 0, 0));
    }

    if (ssm) {
        const QString name = QString::fromStdString(modelDisplayName(ssm->model));
        if (ssmValue) {
            auto* line = new QCPItemStraightLine(plot);
            line->setClipAxisRect(rect);
            line->point1->setAxes(x, y);
            line->point2->setAxes(x, y);
            line->point1->setCoords(0.0, *ssmValue);
            line->point2->setCoords(1.0, *ssmValue);
            line->setPen(QPen(Qt::black, 1.5, Qt::DashLine));
        }
        auto* label = new QCPItemText(plot);
        label->setClipAxisRect(rect);
        label->position->setAxes(x, y);
        label->position->setCoords(0.35, ssmValue ? *ssmValue : top * 1.15);
        label->setPositionAlignment(Qt::AlignLeft | Qt::AlignBottom);
        label->setText(ssmValue ? QString("%1 %2").arg(name).arg(*ssmValue, 0, 'g', 4)
                                : QString("%1 %2").arg(name, QString::fromStdString(nrmseText(
                                                                 scoreOf(*ssm, prediction),
                                                                 ssm->outcome.status))));
    }
}

std::optional<NrmseBarPlace> nrmseBarPlace(const koopman::SweepResult& result,
                                           const koopman::SweepCell& cell) {
    if (cell.baseline || result.bestOf(cell.basis, cell.model, cell.delays) != &cell)
        return std::nullopt;
    const auto models = koopmanModels(result);
    const auto& bases = result.request.bases;
    const auto m = std::find(models.begin(), models.end(), cell.model);
    const auto b = std::find(bases.begin(), bases.end(), cell.basis);
    if (m == models.end() || b == bases.end())
        return std::nullopt;
    return NrmseBarPlace{barKey(std::size_t(m - models.begin()), std::size_t(b - bases.begin()), bases.size()),
                         barWidthFor(bases.size())};
}

const koopman::SweepCell* nrmseBarCellAt(const koopman::SweepResult& result, int delays, double key) {
    const auto models = koopmanModels(result);
    const auto& bases = result.request.bases;
    const double width = barWidthFor(bases.size());
    for (std::size_t m = 0; m < models.size(); ++m)
        for (std::size_t b = 0; b < bases.size(); ++b)
            if (std::abs(key - barKey(m, b, bases.size())) <= width / 2)
                return result.bestOf(bases[b], models[m], delays);
    return nullptr;
}

} // namespace kw
