#include "gui/plots/PlotExport.h"

#include <QFileInfo>
#include <QSettings>
#include <QSvgGenerator>
#include <qcustomplot.h>

#include <algorithm>

namespace kw {

namespace {
constexpr int kMinDpi = 36;
constexpr int kMaxDpi = 1200;
const char* kDpiKey = "export/pngDpi";
} // namespace

int rememberedPngDpi() {
    const int dpi = QSettings().value(QLatin1String(kDpiKey), 300).toInt();
    return dpi < kMinDpi || dpi > kMaxDpi ? 300 : dpi;
}

void rememberPngDpi(int dpi) { QSettings().setValue(QLatin1String(kDpiKey), std::clamp(dpi, kMinDpi, kMaxDpi)); }

QString exportPlot(QCustomPlot* plot, const QString& path, int width, int height, int dpi) {
    if (dpi < kMinDpi || dpi > kMaxDpi)
        return QObject::tr("%1: a resolution of %2 dpi is outside 36 … 1200").arg(path).arg(dpi);
    const QString suffix = QFileInfo(path).suffix().toLower();
    bool ok = false;
    if (suffix == QLatin1String("png")) {
        ok = plot->savePng(path, width, height, double(dpi) / kScreenDpi, -1, dpi,
                           QCP::ruDotsPerInch);
    } else if (suffix == QLatin1String("pdf")) {
        ok = plot->savePdf(path, width, height);
    } else if (suffix == QLatin1String("svg")) {
        QSvgGenerator svg;
        svg.setFileName(path);
        svg.setSize(QSize(width, height));
        svg.setViewBox(QRect(0, 0, width, height));
        svg.setTitle(QStringLiteral("Koopman Workbench plot"));
        QCPPainter painter;
        ok = painter.begin(&svg);
        if (ok) {
            plot->toPainter(&painter, width, height);
            ok = painter.end();
        }
        ok = ok && QFileInfo::exists(path);
    } else {
        return QObject::tr("%1: unknown plot format '%2' (png, pdf or svg)").arg(path, suffix);
    }
    return ok ? QString() : QObject::tr("%1: cannot write the plot").arg(path);
}

} // namespace kw
