// Export → Current plot → "PNG at another resolution…", driven as a user would, offscreen:
// the file dialog with that filter, then the resolution asked for (150 dpi) — the PNG has
// the plot's size scaled to 150 dpi and stores 150 dpi; the choice is offered first the
// next time.
#include "gui/MainWindow.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/plots/PlotExport.h"
#include "registry/PluginRegistry.h"

#include "GuiFixture.h"

#include <QAction>
#include <QApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <QLineEdit>
#include <QImage>
#include <QInputDialog>
#include <QMenuBar>
#include <QSettings>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>
#include <qcustomplot.h>

#include <cmath>
#include <functional>

namespace {

/// Runs `answer` on the first modal dialog of type T that opens (polling, as the static
/// QFileDialog / QInputDialog functions block in their own event loop).
template <class T> void whenModal(std::function<void(T*)> answer, int triesLeft = 200) {
    QTimer::singleShot(25, [answer, triesLeft] {
        if (auto* dialog = qobject_cast<T*>(QApplication::activeModalWidget())) {
            answer(dialog);
            return;
        }
        if (triesLeft > 0)
            whenModal<T>(answer, triesLeft - 1);
    });
}

/// Types `path` as the file to save: the dialog fills in its start name once its folder is
/// read, after it is shown, so the choice is made again once that has happened.
void chooseFile(QFileDialog* files, const QString& path) {
    files->setDirectory(QFileInfo(path).absolutePath());
    auto* name = files->findChild<QLineEdit*>(QStringLiteral("fileNameEdit"));
    QVERIFY(name);
    for (int settled = 0, tries = 0; settled < 3 && tries < 100; ++tries) {
        name->setText(QFileInfo(path).fileName());
        QTest::qWait(50);
        settled = files->selectedFiles() == QStringList{path} ? settled + 1 : 0;
    }
    QCOMPARE(files->selectedFiles(), QStringList{path});
}

QAction* actionNamed(QMenuBar* bar, const QString& prefix) {
    for (QAction* menu : bar->actions())
        if (menu->menu())
            for (QAction* a : menu->menu()->actions())
                if (a->text().remove(QLatin1Char('&')).startsWith(prefix))
                    return a;
    return nullptr;
}

} // namespace

class PngResolutionTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::unique_ptr<kw::MainWindow> window_;

private slots:
    void initTestCase() {
        registry_ = kwtest::loadPlugins();
        QSettings().clear(); // 300 dpi offered first, as on a first start
        window_ = kwtest::openWindow(*registry_, kwtest::pendulumSession(), QSize(1366, 690));
        QVERIFY(window_);
        window_->plotsPanel()->tabs()->setCurrentIndex(1); // the modeling bar chart
        QApplication::processEvents();
    }

    void anotherResolutionIsAskedForWrittenAndRemembered() {
        QCOMPARE(kw::rememberedPngDpi(), 300);
        QAction* exportPlot = actionNamed(window_->menuBar(), QStringLiteral("Current plot"));
        QVERIFY(exportPlot);
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("bars.png"));
        const QString other = QStringLiteral("PNG at another resolution… (*.png)");
        QStringList offered;
        bool asked = false;
        whenModal<QFileDialog>([&](QFileDialog* files) {
            offered = files->nameFilters();
            files->selectNameFilter(other);
            chooseFile(files, path);
            whenModal<QInputDialog>([&](QInputDialog* resolution) {
                asked = true;
                QCOMPARE(resolution->intValue(), 300); // the remembered one first
                resolution->setIntValue(150);
                resolution->accept();
            });
            static_cast<QDialog*>(files)->accept(); // QFileDialog::accept is protected
        });
        exportPlot->trigger();
        QVERIFY(offered.contains(other));
        QCOMPARE(offered.first(), QStringLiteral("PNG at 300 dpi (*.png)"));
        QVERIFY(asked);

        const QImage png(path);
        QVERIFY2(!png.isNull(), qPrintable(path + QStringLiteral(": ") + window_->statusText()));
        QCustomPlot* plot = window_->plotsPanel()->modelingBars();
        QCOMPARE(png.width(), int(std::lround(plot->width() * 150.0 / kw::kScreenDpi)));
        QCOMPARE(png.height(), int(std::lround(plot->height() * 150.0 / kw::kScreenDpi)));
        const int dotsPerMetre = int(std::lround(150 / 0.0254));
        QVERIFY(std::abs(png.dotsPerMeterX() - dotsPerMetre) <= 1);
        QVERIFY(std::abs(png.dotsPerMeterY() - dotsPerMetre) <= 1);

        // Remembered: the next export offers 150 dpi first, and saves at it without asking.
        QCOMPARE(kw::rememberedPngDpi(), 150);
        const QString again = dir.filePath(QStringLiteral("again.png"));
        whenModal<QFileDialog>([&](QFileDialog* files) {
            offered = files->nameFilters();
            chooseFile(files, again);
            static_cast<QDialog*>(files)->accept(); // QFileDialog::accept is protected
        });
        exportPlot->trigger();
        QVERIFY2(offered.first() == QStringLiteral("PNG at 150 dpi (*.png)"),
                 qPrintable(offered.join(QStringLiteral(" | "))));
        QCOMPARE(QImage(again).width(), png.width());
    }

    void cleanupTestCase() { window_.reset(); }
};

QTEST_MAIN(PngResolutionTest)
#include "PngResolutionTest.moc"
