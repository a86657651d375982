#include "report/FigureSupport.h"

#include "koopman/Error.h"

#include <qcustomplot.h>

namespace kw {

std::vector<QCPAxisRect*> resetPlot(QCustomPlot* plot, const QString& title, int panels) {
    plot->clearPlottables();
    plot->clearItems();
    // The legend lives in a layout of the previous figure; take it out first so clearing the
    // layout (which deletes the rects) does not delete it too.
    if (plot->legend && plot->legend->layout())
        plot->legend->layout()->take(plot->legend);
    plot->plotLayout()->clear();
    plot->plotLayout()->simplify();

    plot->plotLayout()->addElement(0, 0,
                                   new QCPTextElement(plot, title, QFont("sans", 11, QFont::Bold)));
    // The legend is a row of its own under the title, never an inset on the data: a legend
    // inside an axis rect hides the curves (and the "diverged here" mark) beneath it.
    if (!plot->legend)
        plot->legend = new QCPLegend;
    plot->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
    plot->legend->setWrap(6);
    plot->legend->setBorderPen(Qt::NoPen);
    plot->legend->setVisible(true);
    std::vector<QCPAxisRect*> rects;
    if (panels > 0) {
        // Centred at its own width: [space][legend][space], the legend's column (and the
        // row) stretched as little as its entries allow.
        auto* row = new QCPLayoutGrid;
        plot->plotLayout()->addElement(1, 0, row);
        row->addElement(0, 0, new QCPLayoutElement(plot));
        row->addElement(0, 1, plot->legend);
        row->addElement(0, 2, new QCPLayoutElement(plot));
        row->setColumnStretchFactors({1.0, 0.001, 1.0});
        row->setMargins(QMargins(0, 0, 0, 0));
        plot->plotLayout()->setRowStretchFactor(1, 0.001);
    }
    for (int i = 0; i < panels; ++i) {
        auto* rect = new QCPAxisRect(plot);
        plot->plotLayout()->addElement(i + 2, 0, rect);
        rects.push_back(rect);
    }
    if (panels == 0)
        plot->legend->setVisible(false);
    return rects;
}

void savePlot(QCustomPlot* plot, const std::filesystem::path& base, int width, int height) {
    plot->resize(width, height);
    plot->replot();
    const QString png = QString::fromStdString(base.string() + ".png");
    const QString pdf = QString::fromStdString(base.string() + ".pdf");
    if (!plot->savePng(png, width, height))
        throw koopman::InputError("report: cannot write " + png.toStdString());
    if (!plot->savePdf(pdf, width, height))
        throw koopman::InputError("report: cannot write " + pdf.toStdString());
}

} // namespace kw
