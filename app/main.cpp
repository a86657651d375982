// koopman-workbench: the desktop workbench (CONTRACT.md "Desktop"). Scripted use runs under
// QT_QPA_PLATFORM=offscreen: open a session, optionally sweep, export everything, save
// screenshots, quit (docs/user-guide.md).
#include "gui/MainWindow.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/PlotsPanel.h"
#include "koopman/BuildInfo.h"
#include "registry/PluginRegistry.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QTimer>

#include <cstdio>
#include <functional>

int main(int argc, char** argv) {
    kw::quietPluginLoaderLogging();
    // --help must work without a display: answer it before a QApplication needs a platform.
    for (int i = 1; i < argc; ++i)
        if (qstrcmp(argv[i], "--help") == 0 || qstrcmp(argv[i], "-h") == 0)
            qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("koopman-workbench"));
    QApplication::setOrganizationName(QStringLiteral("koopman-workbench"));
    QApplication::setApplicationVersion(QStringLiteral(KW_VERSION));

    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral("Koopman Workbench: EDMD Koopman models of soft robots."));
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument(QStringLiteral("SESSION"),
                                 QStringLiteral("Session folder, session.json, .csv, .mat or a workspace."));
    parser.addOptions({
        {QStringLiteral("plugin-dir"), QStringLiteral("Search DIR for plugins first."), QStringLiteral("DIR")},
        {QStringLiteral("sweep"), QStringLiteral("Run the sweep set up by --bases/--models/--degrees at start.")},
        {QStringLiteral("bases"), QStringLiteral("Bases of the sweep (comma-separated)."), QStringLiteral("B,…")},
        {QStringLiteral("models"), QStringLiteral("Models of the sweep (comma-separated)."), QStringLiteral("M,…")},
        {QStringLiteral("degrees"), QStringLiteral("Degree range of the sweep, e.g. 1-3."), QStringLiteral("P1-P2")},
        {QStringLiteral("export-all"), QStringLiteral("After the sweep, write the report folder DIR."), QStringLiteral("DIR")},
        {QStringLiteral("screenshots"), QStringLiteral("Save a PNG of each panel into DIR."), QStringLiteral("DIR")},
        {QStringLiteral("window-size"),
         QStringLiteral("Size the window WxH pixels (default with --screenshots: 1366x768)."), QStringLiteral("WxH")},
        {QStringLiteral("quit"), QStringLiteral("Quit when the scripted steps are done.")},
    });
    parser.process(app);

    kw::PluginRegistry registry(parser.values(QStringLiteral("plugin-dir")));
    registry.load();
    kw::MainWindow window(registry);
    // The user guide's screenshots are of a 1366x768 laptop screen unless told otherwise.
    QString size = parser.value(QStringLiteral("window-size"));
    if (size.isEmpty() && parser.isSet(QStringLiteral("screenshots")))
        size = QStringLiteral("1366x768");
    if (!size.isEmpty()) {
        const QStringList wh = size.split(QLatin1Char('x'));
        bool okW = false, okH = false;
        const int w = wh.value(0).toInt(&okW), h = wh.value(wh.size() - 1).toInt(&okH);
        if (wh.size() != 2 || !okW || !okH || w < 200 || h < 200 || w > 10000 || h > 10000) {
            std::fprintf(stderr, "koopman-workbench: --window-size: expected WxH such as 1366x768, got %s\n",
                         qPrintable(size));
            return 2;
        }
        window.resize(w, h);
    }
    window.show();

    const QStringList positional = parser.positionalArguments();
    if (!positional.isEmpty() && !window.openPath(positional.first())) {
        std::fprintf(stderr, "koopman-workbench: cannot open %s (see the Log panel)\n",
                     qPrintable(positional.first()));
        if (parser.isSet(QStringLiteral("quit")))
            return 2;
    }
    auto* setup = window.modelSetupPanel();
    if (parser.isSet(QStringLiteral("bases")))
        setup->setSweepBases(parser.value(QStringLiteral("bases")).split(','));
    if (parser.isSet(QStringLiteral("models")))
        setup->setSweepModels(parser.value(QStringLiteral("models")).split(','));
    if (parser.isSet(QStringLiteral("degrees"))) {
        const QStringList r = parser.value(QStringLiteral("degrees")).split('-');
        setup->setSweepDegrees(r.value(0).toInt(), r.value(r.size() - 1).toInt());
    }
    int exitCode = 0;
    auto finish = [&]() {
        if (parser.isSet(QStringLiteral("export-all"))) {
            const QString error = window.exportEverything(parser.value(QStringLiteral("export-all")));
            if (!error.isEmpty()) {
                std::fprintf(stderr, "koopman-workbench: %s\n", qPrintable(error));
                exitCode = 1;
            }
        }
        if (parser.isSet(QStringLiteral("screenshots"))) {
            const QString error = window.saveScreenshots(parser.value(QStringLiteral("screenshots")));
            if (!error.isEmpty()) {
                std::fprintf(stderr, "koopman-workbench: %s\n", qPrintable(error));
                exitCode = 1;
            }
        }
        if (parser.isSet(QStringLiteral("quit")))
            QTimer::singleShot(0, &app, [&]() { app.exit(exitCode); });
    };
    // After a sweep the best cell's traces are simulated off-thread: the screenshots wait for
    // them (at most 60 s) so the Traces tab shows them.
    std::function<void(int)> finishWhenDrawn = [&](int waitedMs) {
        if (window.plotsPanel()->tracesPending() && waitedMs < 60000)
            QTimer::singleShot(50, &app, [&, waitedMs] { finishWhenDrawn(waitedMs + 50); });
        else
            finish();
    };
    if (parser.isSet(QStringLiteral("sweep"))) {
        QObject::connect(&window, &kw::MainWindow::jobFinished, &app, [&] { finishWhenDrawn(0); },
                         Qt::SingleShotConnection);
        QTimer::singleShot(0, &window, &kw::MainWindow::runSweep);
    } else if (parser.isSet(QStringLiteral("export-all")) || parser.isSet(QStringLiteral("screenshots")) ||
               parser.isSet(QStringLiteral("quit"))) {
        QTimer::singleShot(200, &app, finish);
    }
    const int rc = app.exec();
    return exitCode ? exitCode : rc;
}
