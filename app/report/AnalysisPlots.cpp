#include "report/AnalysisPlots.h"

#include "report/FigureSupport.h"
#include "report/SweepTables.h"
#include "report/TracePlot.h"

#include "koopman/Error.h"
#include "koopman/analysis/StateMatrices.h"

#include <qcustomplot.h>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace kw {

namespace {

constexpr double kPi = 3.14159265358979323846;

QColor lineColor(int index) { // Okabe–Ito, as the GUI's plots
    static const QColor palette[] = {
        QColor(0, 114, 178), QColor(213, 94, 0),   QColor(0, 158, 115), QColor(204, 121, 167),
        QColor(230, 159, 0), QColor(86, 180, 233), QColor(0, 0, 0)};
    return palette[index % 7];
}

QString name(const koopman::Channel& c) {
    return QString::fromStdString(c.name);
}

/// `text` broken at spaces into lines of at most `width` characters (a longer word stays whole).
QString wrapped(const QString& text, int width) {
    QStringList lines;
    QString line;
    for (const QString& word : text.split(QLatin1Char(' '), Qt::SkipEmptyParts)) {
        if (!line.isEmpty() && line.size() + 1 + word.size() > width) {
            lines << line;
            line.clear();
        }
        line += (line.isEmpty() ? QString() : QStringLiteral(" ")) + word;
    }
    if (!line.isEmpty())
        lines << line;
    return lines.join(QLatin1Char('\n'));
}

/// Text in the middle of an axis rect (for "no frequency response: …"), wrapped: a note such as
/// a KNM's is a sentence, and one line of it was cut at both edges of the square pole plot
/// (about 210 px wide in the Analysis tab at 1366×768).
void centreText(QCustomPlot* plot, QCPAxisRect* rect, const QString& text) {
    auto* item = new QCPItemText(plot);
    item->setClipAxisRect(rect);
    item->position->setType(QCPItemPosition::ptAxisRectRatio);
    item->position->setAxisRect(rect);
    item->position->setCoords(0.5, 0.5);
    item->setText(wrapped(text, 28));
    item->setTextAlignment(Qt::AlignCenter);
    item->setBrush(QBrush(Qt::white)); // over the unit circle and the grid, still legible
    item->setPadding(QMargins(4, 2, 4, 2));
    item->setColor(QColor(90, 90, 90));
}

void bandLines(QCustomPlot* plot, QCPAxis* x, QCPAxis* y, double lastLag, double band,
               bool inLegend) {
    for (double sign : {1.0, -1.0}) {
        auto* g = plot->addGraph(x, y);
        g->setData(QVector<double>{-0.5, lastLag + 0.5}, QVector<double>{sign * band, sign * band});
        g->setPen(QPen(QColor(150, 150, 150), 1.0, Qt::DashLine));
        g->setName(QStringLiteral("99 % band"));
        if (!inLegend || sign < 0)
            g->removeFromLegend();
    }
}

std::string fileStem(const std::string& modelId) {
    std::string n = modelDisplayName(modelId);
    std::transform(n.begin(), n.end(), n.begin(),
                   [](unsigned char c) { return std::isalnum(c) ? char(std::tolower(c)) : '-'; });
    return n;
}

} // namespace

void fillPolePlot(QCustomPlot* plot, const koopman::ModelAnalysis& a, const QString& title) {
    const auto rects = resetPlot(plot, title, 1);
    // Short entries with small icons, two a row (set before the entries are added: the grid
    // wraps as they come): the square plot beside the mode table is about 280 px wide on a
    // 1366-pixel screen, where "unit circle", "eigenvalues (n)" and "outside the unit circle
    // (n)" in one row were cut to "un / eigenv / outside the".
    plot->legend->setIconSize(16, 10);
    plot->legend->setWrap(2);
    QCPAxis* x = rects[0]->axis(QCPAxis::atBottom);
    QCPAxis* y = rects[0]->axis(QCPAxis::atLeft);
    x->setLabel(QStringLiteral("Re \u03bb"));
    y->setLabel(QStringLiteral("Im \u03bb"));
    auto* circle = new QCPCurve(x, y);
    QVector<double> t, cx, cy;
    for (int i = 0; i <= 360; ++i) {
        t.push_back(i);
        cx.push_back(std::cos(i * kPi / 180.0));
        cy.push_back(std::sin(i * kPi / 180.0));
    }
    circle->setData(t, cx, cy);
    circle->setPen(QPen(QColor(120, 120, 120), 1.0, Qt::DashLine));
    circle->setName(QStringLiteral("|\u03bb| = 1"));
    if (!a.hasStateMatrix) {
        centreText(plot, rects[0], QString::fromStdString(a.note));
        x->setRange(-1.2, 1.2);
        y->setRange(-1.2, 1.2);
        return;
    }
    QVector<double> inRe, inIm, outRe, outIm;
    for (const koopman::Mode& m : a.modes) {
        const bool outside = m.magnitude > 1.0 + 1e-9;
        (outside ? outRe : inRe).push_back(m.lambda.real());
        (outside ? outIm : inIm).push_back(m.lambda.imag());
    }
    auto scatter = [&](const QVector<double>& re, const QVector<double>& im, const QColor& colour,
                       const QString& label) {
        auto* g = plot->addGraph(x, y);
        g->setLineStyle(QCPGraph::lsNone);
        g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCross, colour, 9));
        g->setData(re, im, false);
        g->setName(label);
        return g;
    };
    scatter(inRe, inIm, lineColor(0), QStringLiteral("|\u03bb| \u2264 1 (%1)").arg(inRe.size()));
    if (!outRe.isEmpty())
        scatter(outRe, outIm, QColor(200, 0, 0),
                QStringLiteral("|\u03bb| > 1 (%1)").arg(outRe.size()));
    const double r = std::max(1.1, a.spectralRadius * 1.1);
    x->setRange(-r, r);
    y->setRange(-r, r);
    // Four ticks, not QCustomPlot's five: on the 280-pixel plot an unstable model's
    // "-30 -20 -10 0 10 20 30" ran into one another; the unit circle keeps -1, 0 and 1.
    x->ticker()->setTickCount(4);
    y->ticker()->setTickCount(4);
}

void keepPolePlotSquare(QCustomPlot* plot) {
    QObject::connect(plot, &QCustomPlot::afterLayout, plot, [plot] {
        if (plot->axisRectCount() > 0) {
            QCPAxisRect* rect = plot->axisRect(0);
            QCPAxis* x = rect->axis(QCPAxis::atBottom);
            QCPAxis* y = rect->axis(QCPAxis::atLeft);
            // Widen whichever axis is short so one unit has the same length on both.
            const double span = std::max(x->range().size(), y->range().size());
            const double w = rect->width(), h = rect->height();
            if (w > 0 && h > 0) {
                if (w >= h) {
                    y->setRange(y->range().center(), span, Qt::AlignCenter);
                    x->setScaleRatio(y, 1.0);
                } else {
                    x->setRange(x->range().center(), span, Qt::AlignCenter);
                    y->setScaleRatio(x, 1.0);
                }
            }
        }
    });
}

void fillBodePlot(QCustomPlot* plot, const koopman::ModelAnalysis& a, const QString& title) {
    const auto rects = resetPlot(plot, title, 2);
    QCPAxis* mx = rects[0]->axis(QCPAxis::atBottom);
    QCPAxis* my = rects[0]->axis(QCPAxis::atLeft);
    QCPAxis* px = rects[1]->axis(QCPAxis::atBottom);
    QCPAxis* py = rects[1]->axis(QCPAxis::atLeft);
    for (QCPAxis* axis : {mx, px}) {
        axis->setScaleType(QCPAxis::stLogarithmic);
        axis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
    }
    my->setLabel(QStringLiteral("magnitude (dB)"));
    py->setLabel(QStringLiteral("phase (deg)"));
    px->setLabel(QStringLiteral("frequency (%1)").arg(QString::fromStdString(a.frequencyUnit())));
    if (!a.frequencyResponse) {
        centreText(
            plot, rects[0],
            QString::fromStdString(a.note.empty() ? std::string("no frequency response") : a.note));
        plot->legend->setVisible(false);
        return;
    }
    const koopman::FrequencyResponse& fr = *a.frequencyResponse;
    const QVector<double> f(fr.frequencies.begin(), fr.frequencies.end());
    int series = 0;
    for (std::size_t j = 0; j < fr.gain.size(); ++j)
        for (std::size_t i = 0; i < fr.gain[j].size(); ++i, ++series) {
            const auto& g = fr.gain[j][i];
            QVector<double> db, phase;
            for (const auto& v : g)
                db.push_back(koopman::magnitudeDb(v));
            const std::vector<double> unwrapped = koopman::unwrappedPhaseDegrees(g);
            phase = QVector<double>(unwrapped.begin(), unwrapped.end());
            const QPen pen(lineColor(series), 1.4);
            auto* m = plot->addGraph(mx, my);
            m->setPen(pen);
            m->setName(QStringLiteral("%1 \u2192 %2").arg(name(a.inputs[i]), name(a.outputs[j])));
            m->setData(f, db, true);
            auto* p = plot->addGraph(px, py);
            p->setPen(pen);
            p->setData(f, phase, true);
            p->removeFromLegend();
        }
    plot->rescaleAxes();
    for (QCPAxis* axis : {my, py}) {
        const QCPRange r = axis->range();
        const double pad = std::max(1.0, 0.05 * r.size());
        axis->setRange(r.lower - pad, r.upper + pad);
    }
}

void fillHorizonPlot(QCustomPlot* plot, const koopman::ModelAnalysis& a, const QString& title) {
    const auto rects = resetPlot(plot, title, 1);
    QCPAxis* x = rects[0]->axis(QCPAxis::atBottom);
    QCPAxis* y = rects[0]->axis(QCPAxis::atLeft);
    x->setLabel(QStringLiteral("horizon h (samples)"));
    y->setLabel(QStringLiteral("h-step NRMSE (%1 parts)").arg(QString::fromStdString(a.partsRole)));
    if (!a.horizon) {
        centreText(plot, rects[0], QStringLiteral("open a session for the horizon curve"));
        plot->legend->setVisible(false);
        return;
    }
    QVector<double> h, e;
    for (std::size_t k = 0; k < a.horizon->horizons.size(); ++k)
        if (a.horizon->nrmse[k]) {
            h.push_back(a.horizon->horizons[k]);
            e.push_back(*a.horizon->nrmse[k]);
        }
    auto* g = plot->addGraph(x, y);
    g->setPen(QPen(lineColor(0), 1.6));
    g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, 4));
    g->setName(QStringLiteral("NRMSE"));
    g->setData(h, e, true);
    x->setRange(0, double(a.horizon->horizons.back()) + 1.0);
    g->rescaleValueAxis(false, true);
    y->setRangeLower(0.0);
    y->setRangeUpper(y->range().upper * 1.1 + 1e-12);
    plot->legend->setVisible(false);
}

void fillResidualPlot(QCustomPlot* plot, const koopman::ModelAnalysis& a, const QString& title) {
    const int outputs = std::max<int>(1, int(a.outputs.size()));
    const auto rects = resetPlot(plot, title, a.residuals ? outputs : 1);
    if (!a.residuals) {
        centreText(plot, rects[0], QStringLiteral("open a session for the residual analysis"));
        plot->legend->setVisible(false);
        return;
    }
    const koopman::ResidualCorrelations& r = *a.residuals;
    QVector<double> lags;
    for (int l = 0; l <= r.maxLag; ++l)
        lags.push_back(l);
    for (int j = 0; j < outputs; ++j) {
        QCPAxis* x = rects[std::size_t(j)]->axis(QCPAxis::atBottom);
        QCPAxis* y = rects[std::size_t(j)]->axis(QCPAxis::atLeft);
        y->setLabel(QStringLiteral("residual of %1").arg(name(a.outputs[std::size_t(j)])));
        if (j == outputs - 1)
            x->setLabel(QStringLiteral("lag (samples)"));
        auto series = [&](const std::vector<double>& values, const QColor& colour,
                          const QString& label, QCPScatterStyle::ScatterShape shape) {
            auto* g = plot->addGraph(x, y);
            g->setPen(QPen(colour, 1.3));
            g->setScatterStyle(QCPScatterStyle(shape, colour, 5));
            g->setData(lags, QVector<double>(values.begin(), values.end()), true);
            g->setName(label);
            if (j > 0)
                g->removeFromLegend();
        };
        series(r.autocorrelation[std::size_t(j)], QColor(0, 0, 0),
               QStringLiteral("autocorrelation"), QCPScatterStyle::ssDisc);
        for (std::size_t i = 0; i < a.inputs.size(); ++i)
            series(r.crossCorrelation[std::size_t(j)][i], lineColor(int(i) + 1),
                   QStringLiteral("cross-correlation with %1").arg(name(a.inputs[i])),
                   QCPScatterStyle::ssCircle);
        bandLines(plot, x, y, r.maxLag, r.band, j == 0);
        x->setRange(-0.5, r.maxLag + 0.5);
        y->setRange(-1.05, 1.05);
    }
}

QString cellName(const koopman::SweepCell& cell) {
    QString what = QString::fromStdString(modelDisplayName(cell.model));
    if (cell.baseline)
        return what + QStringLiteral(" (d = %1)").arg(cell.delays);
    return what + QStringLiteral(" (%1, \u03c1 = %2, d = %3)")
                      .arg(QString::fromStdString(cell.basis))
                      .arg(cell.degree)
                      .arg(cell.delays);
}

koopman::ModelAnalysis analyzeCell(const koopman::SweepCell& cell, const koopman::Session& session,
                                   bool withSession) {
    if (!cell.outcome.model)
        throw koopman::InputError("analysis: the cell " + cell.label() + " kept no fitted model");
    koopman::AnalysisSubject subject;
    subject.model = cell.outcome.model.get();
    subject.scaling = &cell.outcome.scaling;
    subject.inputs = session.inputs;
    subject.outputs = session.outputs;
    subject.samplePeriod = koopman::sessionSamplePeriod(session);
    subject.samplePeriodSource = "session";
    if (withSession)
        subject.session = &session;
    return koopman::analyzeModel(subject, {});
}

std::vector<std::filesystem::path> writeAnalysisFigures(const koopman::SweepResult& result,
                                                        const koopman::Session& session,
                                                        const std::filesystem::path& folder,
                                                        int width, int height,
                                                        std::vector<std::string>& warnings) {
    std::vector<std::filesystem::path> files;
    QCustomPlot plot, polePlot;
    keepPolePlotSquare(&polePlot);
    for (const koopman::SweepCell* cell : traceCells(result)) {
        if (!koopman::stateMatricesOf(*cell->outcome.model).hasStateMatrix)
            continue; // the KNM: no poles, no Bode (docs/analysis.md)
        koopman::ModelAnalysis a;
        try {
            a = analyzeCell(*cell, session, false);
        } catch (const std::exception& e) {
            warnings.push_back("report: analysis of " + cell->label() + ": " + e.what());
            continue;
        }
        const std::string stem = fileStem(cell->model);
        const QString title = cellName(*cell);
        fillPolePlot(&polePlot, a,
                     QStringLiteral("%1: eigenvalues (spectral radius %2)")
                         .arg(title)
                         .arg(a.spectralRadius, 0, 'g', 4));
        const int side = std::min(width, height + height / 3);
        const auto poles = folder / ("fig-poles-" + stem);
        savePlot(&polePlot, poles, side, side);
        files.push_back(poles.string() + ".png");
        files.push_back(poles.string() + ".pdf");
        if (!a.frequencyResponse)
            continue;
        fillBodePlot(&plot, a,
                     title + QStringLiteral(": frequency response (output unit per input unit)"));
        const auto bode = folder / ("fig-bode-" + stem);
        savePlot(&plot, bode, width, height + height / 2);
        files.push_back(bode.string() + ".png");
        files.push_back(bode.string() + ".pdf");
    }
    return files;
}

} // namespace kw
