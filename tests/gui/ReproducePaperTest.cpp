// Run → Reproduce the paper, offscreen, on the small study (KW_REPRODUCE_SMALL=1): the
// virtual arms are simulated and swept off the GUI thread with progress, the report's index
// is written and opened, the status says where it is; a cancel writes nothing.
#include "gui/MainWindow.h"
#include "gui/ReproducePaperJob.h"
#include "registry/PluginRegistry.h"

#include <QAction>
#include <QMenuBar>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>

class ReproducePaperTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;
    std::unique_ptr<kw::MainWindow> window_;

private slots:
    void initTestCase() {
        qputenv("KW_REPRODUCE_SMALL", "1");
        QStandardPaths::setTestModeEnabled(true);
        registry_ =
            std::make_unique<kw::PluginRegistry>(QStringList{QStringLiteral(KW_PLUGIN_DIR)});
        registry_->load();
        window_ = std::make_unique<kw::MainWindow>(*registry_);
        window_->show();
    }

    void theSmallStudyIsTheDocumentedOne() {
        const kw::ReproducePaperRequest small =
            kw::ReproducePaperRequest::paper(QStringLiteral("/x"));
        QCOMPARE(small.samples, 600LL);
        QCOMPARE(small.bases, std::vector<std::string>{"monomial"});
        QVERIFY(!small.degreeTable);
        qunsetenv("KW_REPRODUCE_SMALL");
        const kw::ReproducePaperRequest paper =
            kw::ReproducePaperRequest::paper(QStringLiteral("/x"));
        QCOMPARE(paper.samples, 0LL); // the paper's length
        QCOMPARE(paper.bases.size(), std::size_t(5));
        QCOMPARE(paper.models.size(), std::size_t(3));
        QVERIFY(paper.degreeTable);
        qputenv("KW_REPRODUCE_SMALL", "1");
    }

    void theActionIsInTheRunMenuWithAShortcut() {
        QAction* found = nullptr;
        for (QAction* a : window_->findChildren<QAction*>())
            if (a->text()
                    .remove(QLatin1Char('&'))
                    .startsWith(QStringLiteral("Reproduce the paper")))
                found = a;
        QVERIFY(found);
        QCOMPARE(found->shortcut(), QKeySequence(QStringLiteral("Ctrl+Shift+R")));
    }

    void reproducesWritesAndOpensTheReport() {
        QTemporaryDir dir;
        QString opened;
        window_->setReportOpener([&opened](const QString& index) { opened = index; });
        QSignalSpy progress(window_->reproducePaperJob(), &kw::ReproducePaperJob::progress);
        QSignalSpy done(window_.get(), &kw::MainWindow::jobFinished);
        int ticks = 0;
        QTimer probe;
        connect(&probe, &QTimer::timeout, [&ticks] { ++ticks; });
        probe.start(10);
        window_->reproducePaper(dir.path());
        QVERIFY(window_->reproducePaperJob()->isBusy());
        QVERIFY(done.wait(300000));
        probe.stop();
        QVERIFY2(ticks > 0, "the event loop must keep turning while the study runs");
        const QString index = QDir(dir.path()).filePath(QStringLiteral("report/index.md"));
        QVERIFY(QFileInfo::exists(index));
        QCOMPARE(opened, index);
        QVERIFY2(window_->statusText().contains(index), qPrintable(window_->statusText()));
        for (const char* part : {"soft2d/session.json", "soft3d/session.json",
                                 "report/soft2d/tables.md", "report/soft3d/tables.md"})
            QVERIFY2(QFileInfo::exists(QDir(dir.path()).filePath(QLatin1String(part))), part);
        QFile file(index);
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QString text = QString::fromUtf8(file.readAll());
        QVERIFY(text.contains(QStringLiteral("soft2d/tables.md")) &&
                text.contains(QStringLiteral("soft3d/tables.md")));
        // Progress came in order, as shares of the whole job.
        QVERIFY(progress.count() >= 4);
        double last = -1.0;
        for (const QList<QVariant>& p : progress) {
            const double f = p.at(1).toDouble();
            QVERIFY(f >= last && f <= 1.0);
            last = f;
        }
        QVERIFY(!window_->reproducePaperJob()->isBusy());
    }

    void aCancelWritesNothing() {
        QTemporaryDir dir;
        QSignalSpy cancelled(window_->reproducePaperJob(), &kw::ReproducePaperJob::cancelled);
        window_->reproducePaper(dir.path());
        window_->cancelJob();
        QCOMPARE(cancelled.count(), 1);
        QVERIFY(!window_->reproducePaperJob()->isBusy());
        QVERIFY2(window_->statusText().contains(QStringLiteral("cancelled")),
                 qPrintable(window_->statusText()));
        QTest::qWait(2000); // a worker still finishing its step delivers nothing
        QVERIFY(!QFileInfo::exists(QDir(dir.path()).filePath(QStringLiteral("report/index.md"))));
    }
};

QTEST_MAIN(ReproducePaperTest)
#include "ReproducePaperTest.moc"
