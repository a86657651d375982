#include "gui/Screenshots.h"

#include "gui/MainWindow.h"
#include "gui/panels/LogPanel.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "gui/panels/SessionPanel.h"

#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QImage>
#include <QTabWidget>

namespace kw {

namespace {

// Screenshots go into docs/images: a 256-colour palette keeps a full window well under
// 150 KB while the flat UI colours and the plot lines survive unchanged.
bool saveScreenshot(QWidget* widget, const QString& file) {
    const QImage image =
        widget->grab().toImage().convertToFormat(QImage::Format_Indexed8, Qt::ThresholdDither);
    return image.save(file, "PNG", 0);
}

} // namespace

QString saveWindowScreenshots(MainWindow& window, const QString& folder) {
    if (!QDir().mkpath(folder))
        return QObject::tr("%1: cannot create the folder").arg(folder);
    const QList<std::pair<QString, QWidget*>> shots{
        {QStringLiteral("window"), &window},
        {QStringLiteral("session"), window.sessionPanel()},
        {QStringLiteral("model-setup"), window.modelSetupPanel()},
        {QStringLiteral("results"), window.resultsPanel()},
        {QStringLiteral("log"), window.logPanel()}};
    for (const auto& [name, widget] : shots) {
        // A dock tabbed behind another (the Log behind the Results) must be in front to be
        // drawn; a panel in a scroll area sits a few parents below its dock.
        for (QWidget* p = widget->parentWidget(); p; p = p->parentWidget())
            if (auto* dock = qobject_cast<QDockWidget*>(p)) {
                dock->raise();
                break;
            }
        QApplication::processEvents();
        const QString file = QDir(folder).filePath(QStringLiteral("%1.png").arg(name));
        if (!saveScreenshot(widget, file))
            return QObject::tr("%1: cannot write the screenshot").arg(file);
    }
    PlotsPanel* plots = window.plotsPanel();
    for (int i = 0; i < plots->tabs()->count(); ++i) {
        plots->tabs()->setCurrentIndex(i);
        const QString file = QDir(folder).filePath(QStringLiteral("plots-%1.png").arg(i + 1));
        if (!saveScreenshot(plots, file))
            return QObject::tr("%1: cannot write the screenshot").arg(file);
    }
    plots->tabs()->setCurrentIndex(0);
    if (auto* dock = window.findChild<QDockWidget*>(QStringLiteral("resultsDock")))
        dock->raise();
    return {};
}

} // namespace kw
