#include "gui/plots/TraceFigure.h"

#include "gui/plots/PlotStyle.h"
#include "report/FigureSupport.h"
#include "report/SweepTables.h"

#include <qcustomplot.h>

#include <algorithm>

namespace kw {

namespace {

// One cell keeps the report's look (red dashes); several take the palette without its black,
// which is the measured trace's colour, and dash once the palette repeats.
QPen cellPen(int cell, int cellCount) {
    if (cellCount == 1)
        return QPen(QColor(214, 39, 40), 1.2, Qt::DashLine);
    return QPen(seriesColor(cell % 6), 1.4, cell < 6 ? Qt::SolidLine : Qt::DashLine);
}

void markDivergence(QCustomPlot* plot, QCPAxisRect* rect, double time, const QColor& colour,
                    const QString& text, int slot) {
    QCPAxis* x = rect->axis(QCPAxis::atBottom);
    QCPAxis* y = rect->axis(QCPAxis::atLeft);
    auto* line = new QCPItemStraightLine(plot);
    line->setClipAxisRect(rect);
    line->point1->setAxes(x, y);
    line->point2->setAxes(x, y);
    line->point1->setCoords(time, 0.0);
    line->point2->setCoords(time, 1.0);
    line->setPen(QPen(colour, 1.0, Qt::DotLine));
    auto* label = new QCPItemText(plot);
    label->setClipAxisRect(rect);
    label->position->setAxes(x, y);
    label->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
    // Stacked from the bottom, one line a cell, so compared cells' marks do not overlap.
    label->position->setCoords(time, 0.95 - 0.08 * slot);
    label->setPositionAlignment(Qt::AlignLeft | Qt::AlignBottom);
    label->setPadding(QMargins(4, 0, 0, 0));
    label->setText(text);
    label->setColor(colour);
}

} // namespace

QString cellDisplayName(const koopman::SweepCell& cell) {
    const QString model = QString::fromStdString(modelDisplayName(cell.model));
    if (cell.baseline)
        return QStringLiteral("%1 (d = %2)").arg(model).arg(cell.delays);
    return QStringLiteral("%1 / %2 / \u03c1 = %3 (d = %4)")
        .arg(model, QString::fromStdString(cell.basis))
        .arg(cell.degree)
        .arg(cell.delays);
}

TraceSet residualOf(const TraceSet& traces) {
    TraceSet residual = traces;
    residual.title += QObject::tr(" — residual");
    for (std::size_t j = 0; j < residual.measured.size(); ++j)
        for (int k = 0; k < residual.measured[j].size(); ++k) {
            residual.predicted[j][k] = traces.measured[j][k] - traces.predicted[j][k];
            residual.measured[j][k] = 0.0;
        }
    return residual;
}

std::vector<TracePanelRef> fillTraceFigure(QCustomPlot* plot, const TraceFigure& figure) {
    std::vector<TracePanelRef> panels;
    // resetPlot lays out the title, the legend row and one panel; the panel's place takes a
    // grid of columns instead, each headed by its role.
    QCPAxisRect* first = resetPlot(plot, figure.title, 1).front();
    // Compared cells' names are long ("KLM / gaussian / ρ = 1 (d = 1)"): as many a row as
    // the plot's width holds, so none is cut at the edge (set before the entries: a grid
    // wraps only what is added after).
    if (figure.cellNames.size() > 1)
        plot->legend->setWrap(std::max(2, plot->width() / 260));
    plot->plotLayout()->remove(first);
    for (QCPMarginGroup* old :
         plot->findChildren<QCPMarginGroup*>(QStringLiteral("traceColumnMargins")))
        delete old; // the previous figure's rects are gone with the layout
    auto* grid = new QCPLayoutGrid;
    plot->plotLayout()->addElement(2, 0, grid);
    grid->setMargins(QMargins(0, 0, 0, 0));
    const int cellCount = int(figure.cellNames.size());
    for (int c = 0; c < int(figure.columns.size()); ++c) {
        const TraceColumn& column = figure.columns[std::size_t(c)];
        if (column.cells.empty())
            continue;
        const TraceSet& reference = column.cells.front();
        const int outputs = int(reference.measured.size());
        int row = 0;
        if (!column.heading.isEmpty())
            grid->addElement(
                row++, c, new QCPTextElement(plot, column.heading, QFont("sans", 10, QFont::Bold)));
        // The panels of a column share their left and right margins: the time axes line up.
        auto* margins = new QCPMarginGroup(plot);
        margins->setObjectName(QStringLiteral("traceColumnMargins"));
        for (int j = 0; j < outputs; ++j) {
            auto* rect = new QCPAxisRect(plot);
            grid->addElement(row++, c, rect);
            rect->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
            panels.push_back({rect, c, j});
            QCPAxis* x = rect->axis(QCPAxis::atBottom);
            QCPAxis* y = rect->axis(QCPAxis::atLeft);
            const bool legendEntries = c == 0 && j == 0; // one legend entry per line kind
            auto* measured = plot->addGraph(x, y);
            measured->setName(QObject::tr("measured"));
            measured->setPen(QPen(Qt::black, 1.2));
            measured->setData(reference.time, reference.measured[std::size_t(j)], true);
            if (!legendEntries)
                measured->removeFromLegend();
            QCPRange range = valueRange(reference.measured[std::size_t(j)], {});
            for (int k = 0; k < int(column.cells.size()); ++k) {
                const TraceSet& cell = column.cells[std::size_t(k)];
                auto* model = plot->addGraph(x, y);
                model->setName(figure.cellNames.value(k, cell.modelName));
                model->setPen(cellPen(k, cellCount));
                model->setData(reference.time, cell.predicted[std::size_t(j)], true);
                if (!legendEntries)
                    model->removeFromLegend();
                range.expand(
                    valueRange(reference.measured[std::size_t(j)], cell.predicted[std::size_t(j)]));
                if (cell.divergedAtTime)
                    markDivergence(
                        plot, rect, *cell.divergedAtTime, cellPen(k, cellCount).color(),
                        cellCount == 1
                            ? QObject::tr("model diverged here")
                            : QObject::tr("%1 diverged here").arg(figure.cellNames.value(k)),
                        k);
            }
            if (!reference.time.isEmpty())
                x->setRange(reference.time.front(), reference.time.back());
            y->setRange(range);
            x->setLabel(j == outputs - 1 ? QObject::tr("time (s)") : QString());
            y->setLabel(j < int(reference.axisLabels.size()) ? reference.axisLabels[std::size_t(j)]
                                                             : QString());
        }
    }
    return panels;
}

} // namespace kw
