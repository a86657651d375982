// The Serial panel's Control tab (issue 14 item 4), offscreen, against the virtual soft2d rig
// on a pty at 20× speed: a KLM fitted on a recorded excitation run is chosen, a generated sine
// reference is run, and then: the run is in the control session's session.json with
// `recording.kind == "control"`; its `ref_angle` aux is the reference generated here
// independently (koopman::generateReference with the same request); the tab's NRMSE is the
// one recomputed from the run file (METHOD.md §10: t ≥ settle, RMSE(y − r) / range(r)); the
// plot holds the reference, the measured outputs and a prediction over the horizon; a model
// whose output channel differs is refused naming the channel, and nothing is sent, and so is
// a KNM; the emergency stop ends a control run, kept incomplete; the tab's Stop ends one, kept
// complete.
#include "GuiFixture.h"
#include "RigHarness.h"

#include "gui/serial/ControlPlot.h"
#include "gui/serial/ControlTab.h"
#include "gui/serial/ModelChooser.h"
#include "gui/serial/SerialPanel.h"
#include "koopman/control/ReferenceGenerator.h"
#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/SavedModel.h"

#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSettings>
#include <QSignalSpy>
#include <QTabWidget>
#include <QWheelEvent>
#include <QtTest>
#include <qcustomplot.h>

#include <fstream>

namespace {

QCPGraph* graphNamed(QCustomPlot* plot, const QString& name) {
    for (int i = 0; i < plot->graphCount(); ++i)
        if (plot->graph(i)->name() == name)
            return plot->graph(i);
    return nullptr;
}

void writeJson(const QString& path, const nlohmann::json& j) {
    std::ofstream out(path.toStdString());
    out << j.dump(1);
}

nlohmann::json readJson(const QString& path) {
    std::ifstream in(path.toStdString());
    return nlohmann::json::parse(in);
}

std::size_t count(const std::vector<kwtest::LogEntry>& log, koopman::protocol::MessageKind kind) {
    std::size_t n = 0;
    for (const kwtest::LogEntry& e : log)
        n += e.tag == "rx" && e.message && e.message->kind == kind;
    return n;
}

const koopman::Run* runNamed(const koopman::Session& s, const std::string& name) {
    for (const koopman::Run& r : s.runs)
        if (r.name == name)
            return &r;
    return nullptr;
}

} // namespace

class ControlTabTest : public QObject {
    Q_OBJECT

    QTemporaryDir rigDir_;
    std::unique_ptr<kw::PluginRegistry> plugins_;

private slots:
    void initTestCase() {
        kwtest::isolateSerialTest(rigDir_);
        plugins_ = kwtest::loadPlugins();
        if (plugins_->entries("model").empty())
            QSKIP("the model plugins are not built");
    }

    void runsTheControllerOnTheRig() {
        QElapsedTimer wall;
        wall.start();
        kw::serial::VirtualRigOptions options;
        options.speed = 20;
        kwtest::RigHarness rig(options);
        const QString folder = rig.dir.filePath(QStringLiteral("excitation"));
        kw::SerialPanel panel;
        panel.setModelPlugins(plugins_->lookup());
        panel.resize(440, 900);
        panel.show();
        panel.setSessionFolder(folder);
        panel.findChild<QComboBox*>(QStringLiteral("serialPort"))
            ->setCurrentText(rig.server->devicePath());
        QTest::mouseClick(panel.findChild<QPushButton*>(QStringLiteral("serialConnect")),
                          Qt::LeftButton);
        QVERIFY(QTest::qWaitFor([&] { return panel.isConnected(); }, 10000));
        QSignalSpy recorded(&panel, &kw::SerialPanel::runRecorded);

        // An excitation to fit on: 60 s, 600 samples (3 s of wall time).
        panel.findChild<QDoubleSpinBox*>(QStringLiteral("serialDuration"))->setValue(60.0);
        auto* excite = panel.findChild<QPushButton*>(QStringLiteral("serialStart"));
        QTRY_VERIFY_WITH_TIMEOUT(excite->isEnabled(), 5000);
        QTest::mouseClick(excite, Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(recorded.count(), 1, 20000);
        const koopman::Session excitation = koopman::loadSessionFolder(folder.toStdString());
        koopman::FitRequest request;
        request.config.model = "linear";
        request.config.basis = "monomial";
        request.config.delays = 1;
        request.config.basisParams = {{"degree", 2}};
        const koopman::FitOutcome fit = koopman::runFit(excitation, request, plugins_->lookup());
        const nlohmann::json savedJson = koopman::savedModelJson(fit, excitation, "test");
        const QString modelFile = rig.dir.filePath(QStringLiteral("MODEL.json"));
        writeJson(modelFile, savedJson);

        // The Control tab: the model, a generated step reference (settle 2 s, 8 s in all).
        auto* tab = panel.findChild<kw::ControlTab*>();
        QVERIFY(tab);
        auto* chooser = tab->findChild<kw::ModelChooser*>();
        QVERIFY(chooser);
        chooser->chooseFile(modelFile);
        auto* shapes = tab->findChild<QComboBox*>(QStringLiteral("controlReference"));
        shapes->setCurrentIndex(shapes->findText(QStringLiteral("sine (generated)")));
        QVERIFY(shapes->currentIndex() >= 0);
        tab->findChild<QDoubleSpinBox*>(QStringLiteral("controlSettle"))->setValue(2.0);
        tab->findChild<QDoubleSpinBox*>(QStringLiteral("controlDuration"))->setValue(8.0);
        auto* problem = tab->findChild<QLabel*>(QStringLiteral("controlProblem"));
        QVERIFY2(tab->problem().isEmpty(), qPrintable(tab->problem()));
        QVERIFY2(problem->text().startsWith(QStringLiteral("Start runs ctl-01")),
                 qPrintable(problem->text()));
        // Not the excitation session (its aux are only the pressures): one made beside it.
        const QString controlFolder =
            tab->findChild<QLineEdit*>(QStringLiteral("controlSession"))->text();
        QCOMPARE(controlFolder, rig.dir.filePath(QStringLiteral("soft2d-virtual-control")));

        auto* start = tab->findChild<QPushButton*>(QStringLiteral("controlStart"));
        QTRY_VERIFY_WITH_TIMEOUT(start->isEnabled(), 5000);
        auto* setup = tab->findChild<QWidget*>(QStringLiteral("controlSetup"));
        auto* toggle = tab->findChild<QPushButton*>(QStringLiteral("controlSetupToggle"));
        QVERIFY(setup && toggle);
        // A panel that does not start the run (here: it does not hear the request) leaves the
        // page as it was and says so; Start stays usable.
        tab->blockSignals(true);
        QTest::mouseClick(start, Qt::LeftButton);
        tab->blockSignals(false);
        QVERIFY2(problem->text().startsWith(QStringLiteral("The rig is not ready for a run")),
                 qPrintable(problem->text()));
        // (isVisibleTo: the panel may show another of its pages meanwhile)
        QVERIFY(setup->isVisibleTo(tab) && !toggle->isVisibleTo(tab));
        for (const char* name : {"controlPlot", "controlResult"})
            QVERIFY2(!tab->findChild<QWidget*>(QLatin1String(name))->isVisibleTo(tab), name);
        QVERIFY(start->isEnabled());
        QTest::mouseClick(start, Qt::LeftButton);
        // While it runs the setup is read-only and gives its room to the plot; after it the
        // plot stays and "Setup" shows the setup in its place.
        QVERIFY(!setup->isVisible());
        QVERIFY(toggle->isVisible() && !toggle->isEnabled());
        for (const char* name : {"controlPlot", "controlResult"})
            QVERIFY2(tab->findChild<QWidget*>(QLatin1String(name))->isVisible(), name);
        QTRY_COMPARE_WITH_TIMEOUT(recorded.count(), 2, 20000);
        QTRY_VERIFY_WITH_TIMEOUT(toggle->isEnabled(), 2000);
        auto* plotArea = tab->findChild<kw::ControlPlot*>();
        QVERIFY(!setup->isVisible() && plotArea->isVisible());
        QTest::mouseClick(toggle, Qt::LeftButton);
        QVERIFY(setup->isVisible() && !plotArea->isVisible());
        QTest::mouseClick(toggle, Qt::LeftButton);
        QVERIFY(!setup->isVisible() && plotArea->isVisible());
        QCOMPARE(recorded.at(1).at(0).toString(), controlFolder);
        QCOMPARE(recorded.at(1).at(1).toString(), QStringLiteral("ctl-01"));
        QVERIFY(recorded.at(1).at(2).toBool());
        auto* result = tab->findChild<QLabel*>(QStringLiteral("controlResult"));
        QTRY_VERIFY_WITH_TIMEOUT(result->text().contains(QStringLiteral("tracking NRMSE")), 5000);

        // session.json: the control entry.
        const nlohmann::json entry =
            readJson(controlFolder + QStringLiteral("/session.json")).at("runs").at(0);
        QCOMPARE(QString::fromStdString(entry.at("name").get<std::string>()),
                 QStringLiteral("ctl-01"));
        const nlohmann::json& recording = entry.at("recording");
        QCOMPARE(QString::fromStdString(recording.at("kind").get<std::string>()),
                 QStringLiteral("control"));
        QCOMPARE(recording.at("control").at("horizon").get<int>(), 10);
        QVERIFY(recording.at("complete").get<bool>());

        // ref_angle is the reference, generated here independently.
        const koopman::Session session = koopman::loadSessionFolder(controlFolder.toStdString());
        const koopman::Run* run = runNamed(session, "ctl-01");
        QVERIFY(run);
        QCOMPARE(run->t.size(), koopman::Index(80));
        int refColumn = -1;
        for (std::size_t c = 0; c < session.aux.size(); ++c)
            if (session.aux[c].name == "ref_angle")
                refColumn = int(c);
        QVERIFY(refColumn >= 0);
        const koopman::SavedModel saved =
            koopman::loadSavedModelFile(modelFile.toStdString(), plugins_->lookup());
        koopman::ReferenceRequest shape;
        shape.shape = koopman::ReferenceShape::Sine;
        shape.ts = 0.1;
        shape.settle = 2.0;
        shape.duration = 6.0;
        const koopman::Reference expected =
            koopman::generateReference(shape, saved.outputs, saved.scaling.outputs()).reference;
        for (koopman::Index k = 0; k < run->t.size(); ++k) {
            const double want = expected.at(k)(0);
            QVERIFY2(
                std::abs(run->aux(k, refColumn) - want) <= 1e-9 * std::max(1.0, std::abs(want)),
                qPrintable(
                    QStringLiteral("k %1: %2 vs %3").arg(k).arg(run->aux(k, refColumn)).arg(want)));
        }
        // The reference moves: a constant one could not tell a wrong shape from the right one.
        QVERIFY(expected.values.col(0).maxCoeff() - expected.values.col(0).minCoeff() > 5.0);

        // The NRMSE shown, recomputed from the run file: t ≥ settle, RMSE(y − r) / range(r).
        double sum = 0.0, lo = 1e300, hi = -1e300;
        int scored = 0;
        for (koopman::Index k = 0; k < run->t.size(); ++k) {
            if (run->t(k) < 2.0 - 1e-9)
                continue;
            const double r = run->aux(k, refColumn), e = run->y(k, 0) - r;
            sum += e * e;
            lo = std::min(lo, r);
            hi = std::max(hi, r);
            ++scored;
        }
        const double nrmse = std::sqrt(sum / scored) / (hi - lo);
        const QRegularExpression re(QStringLiteral("tracking NRMSE ([0-9.e+-]+) \\(t ≥ 2 s, (\\d+) "
                                                   "samples\\) · solve ms median ([0-9.]+) / max "
                                                   "([0-9.]+) · late (\\d+) of (\\d+)"));
        const auto m = re.match(result->text());
        QVERIFY2(m.hasMatch(), qPrintable(result->text()));
        QCOMPARE(m.captured(2).toInt(), scored);
        QVERIFY2(std::abs(m.captured(1).toDouble() - nrmse) <= 1e-3 * nrmse,
                 qPrintable(QStringLiteral("%1 vs %2").arg(m.captured(1)).arg(nrmse)));
        QVERIFY(m.captured(3).toDouble() <= m.captured(4).toDouble());
        QCOMPARE(m.captured(6).toInt(), 80 - 2); // a solve for k = d … K−2: U 2 … U 79
        qInfo("control_tab: %s (recomputed %.6g)", qPrintable(result->text()), nrmse);

        // The plot: the whole reference, every measured sample, one plan over the horizon.
        auto* plot = tab->findChild<QCustomPlot*>(QStringLiteral("controlPlot"));
        QVERIFY(plot);
        QCPGraph* reference = graphNamed(plot, QStringLiteral("reference"));
        QCPGraph* measured = graphNamed(plot, QStringLiteral("measured"));
        QCPGraph* predicted = graphNamed(plot, QStringLiteral("predicted"));
        QVERIFY(reference && measured && predicted);
        QCOMPARE(reference->dataCount(), 80);
        QCOMPARE(measured->dataCount(), 80);
        for (int k = 0; k < 80; ++k)
            QVERIFY(std::abs(measured->data()->at(k)->value - run->y(k, 0)) <=
                    1e-9 * std::max(1.0, std::abs(run->y(k, 0))));
        QTRY_COMPARE_WITH_TIMEOUT(predicted->dataCount(), 11, 2000); // ŷ_{k+1} … ŷ_{k+1+N_p}
        const double first = predicted->data()->at(0)->key;
        QVERIFY2(std::abs(first - 7.9) < 1e-9, qPrintable(QString::number(first))); // k = 78
        for (int i = 0; i < 11; ++i) {
            QVERIFY(std::abs(predicted->data()->at(i)->key - first - 0.1 * i) < 1e-9);
            QVERIFY(std::isfinite(predicted->data()->at(i)->value));
        }

        // A model fitted on another output channel: refused, the channel named; nothing sent.
        nlohmann::json renamed = savedJson;
        bool changed = false;
        for (const char* key : {"outputs", "output_channels"})
            if (renamed.contains(key) && renamed[key].is_array() && !renamed[key].empty()) {
                auto& c = renamed[key][0];
                if (c.is_object())
                    c["name"] = "bend";
                else
                    c = "bend";
                changed = true;
            }
        QVERIFY(changed);
        const QString renamedFile = rig.dir.filePath(QStringLiteral("MODEL-bend.json"));
        writeJson(renamedFile, renamed);
        chooser->chooseFile(renamedFile);
        // A control run shows its page; there the panel's own Start (an excitation) is not
        // offered, the line above the pages says which Start does what.
        auto* pages = panel.findChild<QTabWidget*>(QStringLiteral("serialPages"));
        auto* topStart = panel.findChild<QPushButton*>(QStringLiteral("serialStart"));
        QCOMPARE(pages->currentWidget(), static_cast<QWidget*>(tab));
        QVERIFY(!topStart->isEnabled());
        const auto* hint = panel.findChild<QLabel*>(QStringLiteral("serialStartBlocker"));
        QVERIFY2(hint->toolTip().contains(QStringLiteral("Start control runs the loop")) ||
                     hint->text().contains(QStringLiteral("Start control runs the loop")),
                 qPrintable(hint->text()));
        pages->setCurrentIndex(0); // the Rig page: the panel's Start is offered again
        QTRY_VERIFY_WITH_TIMEOUT(topStart->isEnabled(), 5000); // the rig is ready again
        pages->setCurrentWidget(tab);
        QVERIFY(!topStart->isEnabled());
        QVERIFY2(tab->problem().contains(QStringLiteral("'bend'")) &&
                     tab->problem().contains(QStringLiteral("output channel 1")),
                 qPrintable(tab->problem()));
        QVERIFY(problem->text().contains(QStringLiteral("'bend'")));
        QVERIFY(!start->isEnabled());
        const std::size_t startsBefore = count(rig.log(), koopman::protocol::MessageKind::Start);
        QTest::mouseClick(start, Qt::LeftButton);
        QTest::qWait(300);
        QCOMPARE(count(rig.log(), koopman::protocol::MessageKind::Start), startsBefore);
        QCOMPARE(startsBefore, std::size_t(2));
        QCOMPARE(recorded.count(), 2);

        QTest::mouseClick(toggle, Qt::LeftButton); // the setup again, to change it
        QVERIFY(setup->isVisible());
        // A KNM (nonlinear in u) is refused with the reason, before Start (when its plugin is
        // built: the fit throws otherwise).
        koopman::FitRequest knm = request;
        knm.config.model = "nonlinear";
        try {
            const koopman::FitOutcome f = koopman::runFit(excitation, knm, plugins_->lookup());
            const QString knmFile = rig.dir.filePath(QStringLiteral("MODEL-knm.json"));
            writeJson(knmFile, koopman::savedModelJson(f, excitation, "test"));
            chooser->chooseFile(knmFile);
            QVERIFY2(tab->problem().contains(QStringLiteral("nonlinear in u")),
                     qPrintable(tab->problem()));
            QVERIFY(!start->isEnabled());
        } catch (const std::exception& e) {
            qInfo("control_tab: no KNM to refuse (%s)", e.what());
        }

        // An output bound that is not a number is named before anything is sent.
        chooser->chooseFile(modelFile);
        auto* yMax = tab->findChild<QLineEdit*>(QStringLiteral("controlYMax"));
        QTest::keyClicks(yMax, QStringLiteral("6O"));
        QVERIFY2(tab->problem().contains(QStringLiteral("y-max: '6O'")),
                 qPrintable(tab->problem()));
        QVERIFY(!start->isEnabled());
        yMax->clear();
        QTest::keyClicks(yMax, QStringLiteral("-")); // "-": no bound on that output
        QVERIFY2(tab->problem().isEmpty(), qPrintable(tab->problem()));
        yMax->clear();
        QTest::keyClicks(yMax, QStringLiteral(" "));
        QVERIFY2(tab->problem().isEmpty(), qPrintable(tab->problem()));

        // The emergency stop ends a control run; it is kept, incomplete.
        tab->findChild<QDoubleSpinBox*>(QStringLiteral("controlDuration"))->setValue(60.0);
        QTRY_VERIFY_WITH_TIMEOUT(start->isEnabled(), 5000);
        QTest::mouseClick(start, Qt::LeftButton);
        // A new run draws new graphs: the old pointers are gone.
        const auto measuredNow = [plot] {
            QCPGraph* g = graphNamed(plot, QStringLiteral("measured"));
            return g ? g->dataCount() : 0;
        };
        QTRY_VERIFY_WITH_TIMEOUT(measuredNow() > 20, 5000);
        panel.emergencyStop();
        QTRY_COMPARE_WITH_TIMEOUT(recorded.count(), 3, 10000);
        QVERIFY(!recorded.at(2).at(2).toBool());
        QCOMPARE(recorded.at(2).at(1).toString(), QStringLiteral("ctl-02"));
        QTRY_VERIFY_WITH_TIMEOUT(result->text().contains(QStringLiteral("incomplete")), 5000);

        // The tab's Stop ends a control run as the recorder's stop does: kept, complete.
        auto* stop = tab->findChild<QPushButton*>(QStringLiteral("controlStop"));
        QTRY_VERIFY_WITH_TIMEOUT(start->isEnabled(), 5000);
        QVERIFY(!stop->isEnabled());
        QTest::mouseClick(start, Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(measuredNow() > 20, 5000);
        QVERIFY(stop->isEnabled());
        QTest::mouseClick(stop, Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(recorded.count(), 4, 10000);
        QCOMPARE(recorded.at(3).at(1).toString(), QStringLiteral("ctl-03"));
        QVERIFY(recorded.at(3).at(2).toBool());
        QTRY_VERIFY_WITH_TIMEOUT(result->text().startsWith(QStringLiteral("ctl-03: tracking")),
                                 5000);
        QVERIFY(!result->text().contains(QStringLiteral("incomplete")));
        const koopman::Session stopped = koopman::loadSessionFolder(controlFolder.toStdString());
        const koopman::Run* short3 = runNamed(stopped, "ctl-03");
        QVERIFY(short3 && short3->t.size() > 20 && short3->t.size() < 600);
        qInfo("control_tab: wall %.1f s", wall.elapsed() / 1000.0);
    }

    void usableInALaptopDock() {
        // At 1366×768 the Serial dock's page area is about 280 px high: the Control page's
        // buttons, result and plot must be on screen without scrolling the dock (its setup
        // scrolls in its own area).
        kw::PluginRegistry registry;
        kw::MainWindow window(registry);
        window.resize(1366, 768);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        auto* dock = window.findChild<QDockWidget*>(QStringLiteral("serialDock"));
        QVERIFY(dock);
        dock->show();
        dock->raise();
        auto* scroll = qobject_cast<QScrollArea*>(dock->widget());
        QVERIFY(scroll);
        auto* pages = window.findChild<QTabWidget*>(QStringLiteral("serialPages"));
        auto* tab = window.findChild<kw::ControlTab*>();
        QVERIFY(pages && tab);
        pages->setCurrentWidget(tab);
        QTest::qWait(50);
        const QRect viewport = scroll->viewport()->rect();
        const auto onScreen = [&](QWidget* w) {
            const QRect at(w->mapTo(scroll->viewport(), QPoint(0, 0)), w->size());
            return w->isVisible() && viewport.contains(at);
        };
        // Before a run there is nothing to plot: the setup has the room, every row shown.
        auto* plot = tab->findChild<QCustomPlot*>(QStringLiteral("controlPlot"));
        QVERIFY(plot && !plot->isVisible());
        auto* setup = tab->findChild<QScrollArea*>(QStringLiteral("controlSetup"));
        QVERIFY2(onScreen(setup) && setup->widget()->height() <= setup->viewport()->height(),
                 qPrintable(QStringLiteral("setup %1 px of %2 shown")
                                .arg(setup->viewport()->height())
                                .arg(setup->widget()->height())));
        for (const char* name : {"controlStart", "controlStop"}) {
            auto* b = tab->findChild<QPushButton*>(QLatin1String(name));
            QVERIFY2(onScreen(b) && b->width() >= b->minimumSizeHint().width(), name);
        }
        QVERIFY(onScreen(tab->findChild<QLabel*>(QStringLiteral("controlProblem"))));
        // After a run the page shows the plot in the setup's place (as Start does): with the
        // result line, on screen and tall enough for its axes to be read.
        auto* area = tab->findChild<kw::ControlPlot*>();
        QVERIFY(area);
        setup->setVisible(false);
        area->setVisible(true);
        auto* result = tab->findChild<QLabel*>(QStringLiteral("controlResult"));
        result->setVisible(true);
        QTest::qWait(50);
        QVERIFY(onScreen(result));
        QVERIFY2(onScreen(plot) && plot->height() >= 150,
                 qPrintable(QStringLiteral("plot %1 px high").arg(plot->height())));
        setup->setVisible(true);
        // Scrolling the setup with the wheel over a weight does not change it (unfocused).
        auto* q = tab->findChild<QDoubleSpinBox*>(QStringLiteral("controlQ"));
        QVERIFY(q && !q->hasFocus());
        QWheelEvent wheel(QPointF(5, 5), q->mapToGlobal(QPointF(5, 5)), QPoint(), QPoint(0, -120),
                          Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
        QApplication::sendEvent(q, &wheel);
        QCOMPARE(q->value(), 1.0);
        qInfo("control_tab: at 1366x768 the dock is %d px wide, the setup %d px high, the plot %d "
              "px high",
              viewport.width(), setup->height(), plot->height());
    }
};

QTEST_MAIN(ControlTabTest)
#include "ControlTabTest.moc"
