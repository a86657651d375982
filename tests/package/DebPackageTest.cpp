// The Debian packages end to end: `cpack -G DEB` in the built release tree (nothing is
// rebuilt), each .deb extracted with `dpkg -x` into a temporary root, and the binaries run
// from there without LD_LIBRARY_PATH: the CLI lists every plugin from the installed folder
// and fits the installed demo session as the build tree's CLI does, the GUI starts offscreen
// and draws its window. Also: Depends from dpkg-shlibdeps, the desktop entry, icons,
// AppStream metadata (appstreamcli validate, skipped where absent), the man page and the SDK
// of the -dev package.
#include "PackageSupport.h"

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QJsonArray>
#include <QRegularExpression>
#include <QSet>
#include <QTemporaryDir>
#include <QXmlStreamReader>
#include <QtTest>

#include <cmath>

using kwpackage::Run;

namespace {

const QString kVersion = QStringLiteral(KW_PROJECT_VERSION);

QStringList listOf(const char* commaList) {
    return QString::fromUtf8(commaList).split(QLatin1Char(','), Qt::SkipEmptyParts);
}

QSet<QString> idsOf(const QJsonArray& plugins) {
    QSet<QString> ids;
    for (const auto& p : plugins)
        ids.insert(p.toObject().value(QStringLiteral("id")).toString());
    return ids;
}

} // namespace

class DebPackageTest : public QObject {
    Q_OBJECT

    QTemporaryDir work_;
    QString runtimeDeb_;
    QString devDeb_;
    QString root_; ///< where both packages are extracted
    QString usr_;  ///< root_/usr, the packaging prefix

    QString installed(const QString& relative) const { return usr_ + QLatin1Char('/') + relative; }
    Run installedCli(const QStringList& arguments) const {
        return kwpackage::run(installed(QStringLiteral("bin/koopman-cli")), arguments,
                              kwpackage::installedEnvironment());
    }
    Run debField(const QString& deb, const QString& field) const {
        return kwpackage::run(QStringLiteral("dpkg-deb"), {QStringLiteral("-f"), deb, field});
    }

private slots:
    void initTestCase() {
        for (const char* needed : {"dpkg-deb", "dpkg-shlibdeps", "file"})
            if (kwpackage::tool(QString::fromUtf8(needed)).isEmpty())
                QSKIP(qPrintable(QStringLiteral("%1 is missing (packaging/install-deps.sh installs "
                                                "it): not a Debian build machine")
                                     .arg(QString::fromUtf8(needed))));
        QVERIFY(work_.isValid());
        const QString out = work_.filePath(QStringLiteral("out"));
        const Run cpack = kwpackage::run(
            QStringLiteral(KW_CPACK_COMMAND),
            {QStringLiteral("-G"), QStringLiteral("DEB"), QStringLiteral("--config"),
             QStringLiteral(KW_BUILD_DIR "/CPackConfig.cmake"), QStringLiteral("-B"), out});
        QVERIFY2(cpack.exitCode == 0, qPrintable(cpack.describe));
        const QStringList debs =
            QDir(out).entryList({QStringLiteral("*.deb")}, QDir::Files, QDir::Name);
        QCOMPARE(debs.size(), 2);
        for (const QString& deb : debs) {
            if (deb.startsWith(QStringLiteral("koopman-workbench-dev_") + kVersion +
                               QLatin1Char('_')))
                devDeb_ = QDir(out).filePath(deb);
            else if (deb.startsWith(QStringLiteral("koopman-workbench_") + kVersion +
                                    QLatin1Char('_')))
                runtimeDeb_ = QDir(out).filePath(deb);
        }
        QVERIFY2(!runtimeDeb_.isEmpty() && !devDeb_.isEmpty(),
                 qPrintable(debs.join(QLatin1Char(' '))));
        root_ = work_.filePath(QStringLiteral("root"));
        usr_ = root_ + QStringLiteral("/usr");
        for (const QString& deb : {runtimeDeb_, devDeb_}) {
            const Run x =
                kwpackage::run(QStringLiteral("dpkg"), {QStringLiteral("-x"), deb, root_});
            QVERIFY2(x.exitCode == 0, qPrintable(x.describe));
        }
    }

    void dependsComeFromShlibdeps() {
        const Run depends = debField(runtimeDeb_, QStringLiteral("Depends"));
        QVERIFY2(depends.exitCode == 0, qPrintable(depends.describe));
        // Versioned libc and Qt entries are what dpkg-shlibdeps writes from the symbols used;
        // the workbench's own libraries are inside the package, never a dependency.
        for (const QString& expected :
             {QStringLiteral("libc6 (>= "), QStringLiteral("libqt6core6 (>= "),
              QStringLiteral("libqt6widgets6 (>= "), QStringLiteral("libmatio11 (>= "),
              QStringLiteral("libqcustomplot2.1-qt6")})
            QVERIFY2(depends.out.contains(expected),
                     qPrintable(expected + " not in " + depends.out));
        QVERIFY2(!depends.out.contains(QStringLiteral("koopman")), qPrintable(depends.out));
        QVERIFY(debField(runtimeDeb_, QStringLiteral("Recommends"))
                    .out.contains(QStringLiteral("qt6-qpa-plugins")));
        const Run devDepends = debField(devDeb_, QStringLiteral("Depends"));
        QVERIFY2(devDepends.out.contains(QStringLiteral("koopman-workbench (= ") + kVersion +
                                         QLatin1Char(')')),
                 qPrintable(devDepends.describe));
        QCOMPARE(debField(devDeb_, QStringLiteral("Architecture")).out.trimmed(),
                 QStringLiteral("all"));
    }

    void runtimePackageHoldsEveryFile() {
        for (const QString& file :
             {QStringLiteral("bin/koopman-cli"), QStringLiteral("bin/koopman-workbench"),
              QStringLiteral("share/applications/koopman-workbench.desktop"),
              QStringLiteral("share/metainfo/" KW_APPSTREAM_ID ".metainfo.xml"),
              QStringLiteral("share/icons/hicolor/scalable/apps/koopman-workbench.svg"),
              QStringLiteral(KW_DATA_SUBDIR "/demo-session/session.json")})
            QVERIFY2(QFileInfo::exists(installed(file)), qPrintable(file));
        // Every plugin the build tree has (the tests' own fixtures live elsewhere).
        const QStringList built =
            QDir(QStringLiteral(KW_PLUGIN_DIR)).entryList({QStringLiteral("*.so")}, QDir::Files);
        QVERIFY(built.size() >= 9);
        const QStringList shipped = QDir(installed(QStringLiteral(KW_PLUGIN_INSTALL_DIR)))
                                        .entryList({QStringLiteral("*.so")}, QDir::Files);
        QCOMPARE(shipped, built);
        // One PNG per hicolor size, of that size.
        for (const QString& size : listOf(KW_ICON_SIZES)) {
            const QString png = installed(
                QStringLiteral("share/icons/hicolor/%1x%1/apps/koopman-workbench.png").arg(size));
            const QImage image(png);
            QVERIFY2(!image.isNull(), qPrintable(png));
            QCOMPARE(image.width(), size.toInt());
            QCOMPARE(image.height(), size.toInt());
            QVERIFY(image.hasAlphaChannel());
        }
    }

    void binariesFindTheirLibrariesInsideTheRoot() {
        // RUNPATH $ORIGIN/../lib: every libkoopman-* resolves inside the extracted root.
        for (const QString& binary :
             {QStringLiteral("bin/koopman-cli"), QStringLiteral("bin/koopman-workbench")}) {
            const Run ldd = kwpackage::run(QStringLiteral("ldd"), {installed(binary)},
                                           kwpackage::installedEnvironment());
            QVERIFY2(ldd.exitCode == 0, qPrintable(ldd.describe));
            QVERIFY2(!ldd.out.contains(QStringLiteral("not found")), qPrintable(ldd.out));
            int ours = 0;
            for (const QString& line : ldd.out.split(QLatin1Char('\n')))
                if (line.contains(QStringLiteral("libkoopman-"))) {
                    ++ours;
                    QVERIFY2(line.contains(QStringLiteral("=> ") + root_), qPrintable(line));
                }
            QVERIFY2(ours >= 3, qPrintable(ldd.out));
        }
    }

    void installedCliFindsEveryPluginInItsOwnFolder() {
        const Run plugins = installedCli({QStringLiteral("plugins"), QStringLiteral("--json")});
        QVERIFY2(plugins.exitCode == 0, qPrintable(plugins.describe));
        const QJsonObject doc = kwpackage::jsonObject(plugins.out);
        QVERIFY2(!doc.isEmpty(), qPrintable(plugins.out));
        const QSet<QString> bases = idsOf(doc.value(QStringLiteral("bases")).toArray());
        QCOMPARE(bases, (QSet<QString>{QStringLiteral("monomial"), QStringLiteral("hermite"),
                                       QStringLiteral("gaussian"), QStringLiteral("fourier"),
                                       QStringLiteral("sparse-fourier")}));
        // All models: the same ids the build tree's CLI finds in the build tree.
        const Run reference = kwpackage::run(QStringLiteral(KW_BIN_DIR "/koopman-cli"),
                                             {QStringLiteral("plugins"), QStringLiteral("--json")});
        QVERIFY2(reference.exitCode == 0, qPrintable(reference.describe));
        const QSet<QString> models = idsOf(doc.value(QStringLiteral("models")).toArray());
        QCOMPARE(
            models,
            idsOf(kwpackage::jsonObject(reference.out).value(QStringLiteral("models")).toArray()));
        for (const char* id : {"linear", "bilinear", "nonlinear", "ssm"})
            QVERIFY2(models.contains(QString::fromUtf8(id)), id);
        const QString folder = QDir::cleanPath(installed(QStringLiteral(KW_PLUGIN_INSTALL_DIR)));
        for (const char* kind : {"bases", "models"})
            for (const auto& p : doc.value(QString::fromUtf8(kind)).toArray()) {
                const QString path = p.toObject().value(QStringLiteral("path")).toString();
                QVERIFY2(QDir::cleanPath(QFileInfo(path).absolutePath()) == folder,
                         qPrintable(path));
            }
        QVERIFY2(doc.value(QStringLiteral("skipped")).toArray().isEmpty(), qPrintable(plugins.out));
        // An installed binary never searches the build tree it was compiled in.
        for (const auto& dir : doc.value(QStringLiteral("search_path")).toArray())
            QVERIFY2(QDir::cleanPath(dir.toString()) !=
                         QDir::cleanPath(QStringLiteral(KW_PLUGIN_DIR)),
                     qPrintable(dir.toString()));
    }

    void installedCliFitsTheInstalledDemoSessionAsTheBuildTreeDoes() {
        const QStringList fit{QStringLiteral("fit"),      QStringLiteral("--model"),
                              QStringLiteral("linear"),   QStringLiteral("--basis"),
                              QStringLiteral("monomial"), QStringLiteral("--degree"),
                              QStringLiteral("2"),        QStringLiteral("--json")};
        const Run run =
            installedCli(QStringList{QStringLiteral("fit"),
                                     installed(QStringLiteral(KW_DATA_SUBDIR "/demo-session"))} +
                         fit.mid(1));
        QVERIFY2(run.exitCode == 0, qPrintable(run.describe));
        const QJsonObject doc = kwpackage::jsonObject(run.out);
        QCOMPARE(doc.value(QStringLiteral("status")).toString(), QStringLiteral("ok"));
        QCOMPARE(doc.value(QStringLiteral("basis")).toString(), QStringLiteral("monomial"));
        const double test = doc.value(QStringLiteral("test"))
                                .toObject()
                                .value(QStringLiteral("nrmse"))
                                .toDouble(-1);
        const double train = doc.value(QStringLiteral("train"))
                                 .toObject()
                                 .value(QStringLiteral("nrmse"))
                                 .toDouble(-1);
        QVERIFY2(std::isfinite(test) && test > 0 && std::isfinite(train) && train > 0,
                 qPrintable(run.out));
        // The same numbers as the build tree's CLI on the source tree's demo session.
        const Run reference =
            kwpackage::run(QStringLiteral(KW_BIN_DIR "/koopman-cli"),
                           QStringList{QStringLiteral("fit"),
                                       QStringLiteral(KW_SOURCE_DIR "/resources/demo-session")} +
                               fit.mid(1));
        QVERIFY2(reference.exitCode == 0, qPrintable(reference.describe));
        const QJsonObject ref = kwpackage::jsonObject(reference.out);
        QCOMPARE(
            test,
            ref.value(QStringLiteral("test")).toObject().value(QStringLiteral("nrmse")).toDouble());
        QCOMPARE(train, ref.value(QStringLiteral("train"))
                            .toObject()
                            .value(QStringLiteral("nrmse"))
                            .toDouble());
    }

    void installedGuiStartsOffscreenAndDrawsItsWindow() {
        const QString gui = installed(QStringLiteral("bin/koopman-workbench"));
        const Run help =
            kwpackage::run(gui, {QStringLiteral("--help")}, kwpackage::installedEnvironment());
        QVERIFY2(help.exitCode == 0, qPrintable(help.describe));
        QVERIFY2(help.out.contains(QStringLiteral("--quit")) &&
                     help.out.contains(QStringLiteral("--screenshots")),
                 qPrintable(help.out));
        const Run version =
            kwpackage::run(gui, {QStringLiteral("--version")}, kwpackage::installedEnvironment());
        QVERIFY2(version.out.contains(kVersion), qPrintable(version.describe));
        const QString shots = work_.filePath(QStringLiteral("shots"));
        QProcessEnvironment env = kwpackage::installedEnvironment();
        // In a sanitizer build this start is a smoke test of the installed binary; the GUI's
        // own leaks are checked in process by tests/gui, not through the window system's.
        if (env.contains(QStringLiteral("ASAN_OPTIONS")))
            env.insert(QStringLiteral("ASAN_OPTIONS"), env.value(QStringLiteral("ASAN_OPTIONS")) +
                                                           QStringLiteral(":detect_leaks=0"));
        const Run start =
            kwpackage::run(gui,
                           {installed(QStringLiteral(KW_DATA_SUBDIR "/demo-session")),
                            QStringLiteral("--screenshots"), shots, QStringLiteral("--quit")},
                           env);
        QVERIFY2(start.exitCode == 0, qPrintable(start.describe));
        for (const char* panel : {"window", "session", "model-setup"}) {
            const QImage image(
                QDir(shots).filePath(QString::fromUtf8(panel) + QStringLiteral(".png")));
            QVERIFY2(!image.isNull() && image.width() > 100 && image.height() > 100, panel);
        }
    }

    void manPageDescribesEveryCommand() {
        const QString page = installed(QStringLiteral("share/man/man1/koopman-cli.1.gz"));
        QVERIFY2(QFileInfo::exists(page), qPrintable(page));
        const Run text = kwpackage::run(QStringLiteral("gzip"), {QStringLiteral("-dc"), page});
        QVERIFY2(text.exitCode == 0, qPrintable(text.describe));
        QVERIFY(text.out.startsWith(QStringLiteral(".\\\" Generated from koopman-cli --help")));
        QVERIFY(text.out.contains(QStringLiteral(".TH KOOPMAN-CLI 1 \"\" \"koopman-workbench ") +
                                  kVersion));
        const Run help = installedCli({QStringLiteral("--help")});
        QVERIFY2(help.exitCode == 0, qPrintable(help.describe));
        static const QRegularExpression commandLine(QStringLiteral("^  ([a-z][a-z0-9-]*)  "),
                                                    QRegularExpression::MultilineOption);
        int commands = 0;
        for (auto it = commandLine.globalMatch(help.out); it.hasNext(); ++commands) {
            const QString command = it.next().captured(1);
            QVERIFY2(text.out.contains(QStringLiteral("\n.SS ") + command + QLatin1Char('\n')),
                     qPrintable(command));
        }
        QVERIFY(commands >= 8);
        // The options fit takes from the plugins' schemas are there, the build path is not.
        QVERIFY(text.out.contains(QStringLiteral("--degree <DEGREE>")));
        QVERIFY(!text.out.contains(QStringLiteral(KW_BIN_DIR)));
    }

    void desktopEntryAndAppStreamMetadataAgree() {
        QFile desktop(installed(QStringLiteral("share/applications/koopman-workbench.desktop")));
        QVERIFY(desktop.open(QIODevice::ReadOnly));
        const QString entry = QString::fromUtf8(desktop.readAll());
        QVERIFY(entry.contains(QStringLiteral("\nExec=koopman-workbench %f\n")));
        QVERIFY(entry.contains(QStringLiteral("\nIcon=koopman-workbench\n")));
        QFile metainfo(
            installed(QStringLiteral("share/metainfo/" KW_APPSTREAM_ID ".metainfo.xml")));
        QVERIFY(metainfo.open(QIODevice::ReadOnly));
        QXmlStreamReader xml(&metainfo);
        QString id, launchable, newestRelease;
        while (!xml.atEnd()) {
            if (xml.readNext() != QXmlStreamReader::StartElement)
                continue;
            if (xml.name() == QLatin1String("id"))
                id = xml.readElementText();
            else if (xml.name() == QLatin1String("launchable"))
                launchable = xml.readElementText();
            else if (xml.name() == QLatin1String("release") && newestRelease.isEmpty())
                newestRelease = xml.attributes().value(QStringLiteral("version")).toString();
        }
        QVERIFY2(!xml.hasError(), qPrintable(xml.errorString()));
        QCOMPARE(id, QStringLiteral(KW_APPSTREAM_ID));
        QCOMPARE(launchable, QStringLiteral("koopman-workbench.desktop"));
        // The newest <release> is this version: a new version adds its entry on top.
        QCOMPARE(newestRelease, kVersion);
        const QString appstreamcli = kwpackage::tool(QStringLiteral("appstreamcli"));
        if (appstreamcli.isEmpty())
            QSKIP("appstreamcli is missing (Debian package appstream): metadata not validated");
        const Run validate =
            kwpackage::run(appstreamcli, {QStringLiteral("validate"), QStringLiteral("--no-net"),
                                          metainfo.fileName()});
        QVERIFY2(validate.exitCode == 0, qPrintable(validate.describe));
    }

    void devPackageHoldsTheSdk() {
        for (const QString& header : listOf(KW_SDK_HEADERS)) {
            QFile shipped(installed(QStringLiteral(KW_SDK_INCLUDE_SUBDIR "/") + header));
            QFile source(QStringLiteral(KW_SOURCE_DIR "/core/include/") + header);
            QVERIFY2(shipped.open(QIODevice::ReadOnly), qPrintable(shipped.fileName()));
            QVERIFY(source.open(QIODevice::ReadOnly));
            QVERIFY2(shipped.readAll() == source.readAll(), qPrintable(header));
        }
        for (const char* file :
             {"KoopmanWorkbenchConfig.cmake", "KoopmanWorkbenchConfigVersion.cmake"})
            QVERIFY2(QFileInfo::exists(installed(QStringLiteral(KW_SDK_CMAKE_SUBDIR "/") +
                                                 QString::fromUtf8(file))),
                     file);
        // The -dev package holds only the SDK; the runtime none of it.
        const Run devFiles =
            kwpackage::run(QStringLiteral("dpkg-deb"), {QStringLiteral("-c"), devDeb_});
        const Run runtimeFiles =
            kwpackage::run(QStringLiteral("dpkg-deb"), {QStringLiteral("-c"), runtimeDeb_});
        for (const QString& line : devFiles.out.split(QLatin1Char('\n'), Qt::SkipEmptyParts))
            if (!line.endsWith(QLatin1Char('/')))
                QVERIFY2(line.contains(QStringLiteral("./usr/" KW_SDK_INCLUDE_SUBDIR "/")) ||
                             line.contains(QStringLiteral("./usr/" KW_SDK_CMAKE_SUBDIR "/")),
                         qPrintable(line));
        QVERIFY(!runtimeFiles.out.contains(QStringLiteral("/include/")));
    }
};

QTEST_GUILESS_MAIN(DebPackageTest)
#include "DebPackageTest.moc"
