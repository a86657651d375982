// The live serial panel, offscreen, against the virtual rig on a pty: the excitation preview
// is METHOD.md §9's signal; the ports of running virtual rigs are listed and the last port is
// remembered; the identity reads as words; a session that does not fit the rig disables Start
// before anything is sent; two runs in a row on one connection, named rec-01 and rec-02; a
// layout that does not move; an emergency stop that says what happened, in red.
#include "RigHarness.h"

#include "gui/MainWindow.h"
#include "gui/serial/RecordingFolder.h"
#include "gui/serial/RunNames.h"
#include "gui/serial/SerialPanel.h"
#include "koopman/data/SessionIo.h"
#include "koopman/rigs/Excitation.h"
#include "registry/PluginRegistry.h"
#include "serial/RigPorts.h"

#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFont>
#include <QFontMetrics>
#include <QGroupBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTabWidget>
#include <QtTest>
#include <qcustomplot.h>

#include <fstream>

#include <unistd.h>

namespace {

QPushButton* button(QWidget& w, const char* name) {
    return w.findChild<QPushButton*>(QLatin1String(name));
}

QString statusText(QWidget& w) {
    return w.findChild<QLabel*>(QStringLiteral("serialStatus"))->text();
}

// Connects `panel` to the rig and waits until Start could be offered.
bool connectPanel(kw::SerialPanel& panel, const QString& path) {
    panel.findChild<QComboBox*>(QStringLiteral("serialPort"))->setCurrentText(path);
    QTest::mouseClick(button(panel, "serialConnect"), Qt::LeftButton);
    return QTest::qWaitFor([&] { return panel.isConnected(); }, 10000);
}

nlohmann::json sessionJson(const QString& folder) {
    std::ifstream in((folder + QStringLiteral("/session.json")).toStdString());
    return nlohmann::json::parse(in);
}

std::size_t count(const std::vector<kwtest::LogEntry>& log, const std::string& tag,
                  koopman::protocol::MessageKind kind) {
    std::size_t n = 0;
    for (const kwtest::LogEntry& e : log)
        n += e.tag == tag && e.message && e.message->kind == kind;
    return n;
}

} // namespace

class SerialPanelTest : public QObject {
    Q_OBJECT

    QTemporaryDir rigDir_; ///< where this test's virtual rigs are announced

private slots:
    void initTestCase() { kwtest::isolateSerialTest(rigDir_); }

    void previewIsTheExcitation() {
        kw::SerialPanel panel;
        const koopman::Matrix u = panel.previewExcitation();
        // Defaults: 60 s at ts 0.1, one channel in [51.2, 153.6], T = 3 s, seed 0.
        QCOMPARE(u.rows(), koopman::Index(600));
        const koopman::Excitation e(1, 51.2, 153.6, 3.0, 0);
        for (koopman::Index k : {koopman::Index(0), koopman::Index(17), koopman::Index(599)})
            QCOMPARE(u(k, 0), e.value(0, double(k) * 0.1));
        auto* preview = panel.findChild<QCustomPlot*>(QStringLiteral("excitationPreview"));
        QVERIFY(preview);
        QCOMPARE(preview->graph(0)->dataCount(), 600);
        auto* emergency = panel.findChild<QPushButton*>(QStringLiteral("emergencyStop"));
        QVERIFY(emergency && emergency->isEnabled());
        // Group titles speak the user's words, not the project's documents.
        for (QGroupBox* g : panel.findChildren<QGroupBox*>())
            QVERIFY2(!g->title().contains(QStringLiteral(".md")), qPrintable(g->title()));
    }

    void emergencyStopIsWholeInALaptopDock() {
        // The Serial dock of a 1366-pixel screen is about 350 px wide. The emergency stop
        // was measured in the normal font but drawn bold (cut to ":MERGENCY STOP (Esc"),
        // and beside Start and Stop it made the panel wider than the dock.
        kw::SerialPanel panel;
        panel.resize(350, 420);
        panel.show();
        QVERIFY(QTest::qWaitForWindowExposed(&panel));
        QVERIFY2(panel.minimumSizeHint().width() <= 350,
                 qPrintable(QString::number(panel.minimumSizeHint().width())));
        QPushButton* stop = button(panel, "emergencyStop");
        QFont bold = stop->font();
        bold.setBold(true);
        const int needed = QFontMetrics(bold).horizontalAdvance(stop->text());
        QVERIFY2(
            needed + 8 <= stop->width(),
            qPrintable(
                QStringLiteral("%1 px of text in a %2 px button").arg(needed).arg(stop->width())));
        QVERIFY(stop->geometry().right() < panel.width());
    }

    void nextRunNameCounts() {
        QCOMPARE(kw::nextFreeRunName(QStringLiteral("rec-01"), {}, QString()),
                 QStringLiteral("rec-01"));
        QCOMPARE(
            kw::nextFreeRunName(QStringLiteral("rec-01"), {QStringLiteral("rec-01")}, QString()),
            QStringLiteral("rec-02"));
        QCOMPARE(kw::nextFreeRunName(QStringLiteral("rec-01"),
                                     {QStringLiteral("rec-01"), QStringLiteral("rec-02")},
                                     QString()),
                 QStringLiteral("rec-03"));
        QCOMPARE(kw::nextFreeRunName(QStringLiteral("take9"), {QStringLiteral("take9")}, QString()),
                 QStringLiteral("take10"));
        QCOMPARE(kw::nextFreeRunName(QStringLiteral("arm"), {QStringLiteral("arm")}, QString()),
                 QStringLiteral("arm-02"));
    }

    void proposedRecordingFolderIsBesideTheSessionAndNeverAMisfit() {
        QTemporaryDir dir;
        const QString demo = dir.filePath(QStringLiteral("demo"));
        QVERIFY(QDir().mkpath(demo));
        const auto none = [](const QString&) { return false; };
        const auto all = [](const QString&) { return true; };
        // Beside the open session, named after the rig.
        QCOMPARE(
            kw::proposeRecordingFolder(demo, QStringLiteral("soft2d"), QStringLiteral("/fb"), none),
            dir.filePath(QStringLiteral("soft2d-recordings")));
        // An existing folder that is not the rig's is skipped; one that is, is reused.
        QVERIFY(QDir().mkpath(dir.filePath(QStringLiteral("soft2d-recordings"))));
        QCOMPARE(
            kw::proposeRecordingFolder(demo, QStringLiteral("soft2d"), QStringLiteral("/fb"), none),
            dir.filePath(QStringLiteral("soft2d-recordings-2")));
        QCOMPARE(
            kw::proposeRecordingFolder(demo, QStringLiteral("soft2d"), QStringLiteral("/fb"), all),
            dir.filePath(QStringLiteral("soft2d-recordings")));
        // A rig name that is no file name is made one.
        QCOMPARE(kw::rigFolderStem(QStringLiteral("arm #2/b")), QStringLiteral("arm--2-b"));
        QCOMPARE(kw::rigFolderStem(QString()), QStringLiteral("rig"));
        // No open session, or one in a folder nobody may write (an installed demo): the
        // fallback folder.
        QCOMPARE(kw::proposeRecordingFolder(QString(), QStringLiteral("soft3d"),
                                            dir.filePath(QStringLiteral("fb")), none),
                 dir.filePath(QStringLiteral("fb/soft3d-recordings")));
        if (geteuid() != 0) { // root writes anywhere: the permission check needs a user
            const QString locked = dir.filePath(QStringLiteral("locked"));
            QVERIFY(QDir().mkpath(locked + QStringLiteral("/demo")));
            QFile(locked).setPermissions(QFileDevice::ReadOwner | QFileDevice::ExeOwner);
            QCOMPARE(kw::proposeRecordingFolder(locked + QStringLiteral("/demo"),
                                                QStringLiteral("soft3d"),
                                                dir.filePath(QStringLiteral("fb")), none),
                     dir.filePath(QStringLiteral("fb/soft3d-recordings")));
            QFile(locked).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner |
                                         QFileDevice::ExeOwner);
        }
    }

    void listsVirtualRigPtysAndRemembersThePort() {
        kw::serial::VirtualRigOptions options;
        options.speed = 20;
        kwtest::RigHarness rig(options);
        // What koopman-cli rig --pty does while it serves, and a socat-style link in /tmp.
        const kw::serial::RigAnnouncement announced(rig.server->devicePath(),
                                                    QStringLiteral("soft2d-virtual"));
        QVERIFY(!announced.file().isEmpty());
        const QString link =
            QStringLiteral("/tmp/kw-serial-test-%1").arg(QCoreApplication::applicationPid());
        QFile::remove(link);
        QVERIFY(QFile::link(rig.server->devicePath(), link));
        kw::SerialPanel panel;
        auto* port = panel.findChild<QComboBox*>(QStringLiteral("serialPort"));
        QVERIFY(port->isEditable());
        QVERIFY2(port->findData(rig.server->devicePath()) >= 0,
                 qPrintable(rig.server->devicePath()));
        QVERIFY(port->itemText(port->findData(rig.server->devicePath()))
                    .contains(QStringLiteral("soft2d-virtual")));
        QVERIFY(port->findData(link) >= 0);
        QVERIFY(port->findData(QStringLiteral("virtual:soft2d")) >= 0);
        QFile::remove(link);

        // Choosing the listed entry connects to its path; the port is remembered.
        port->setCurrentIndex(port->findData(rig.server->devicePath()));
        QTest::mouseClick(button(panel, "serialConnect"), Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(panel.isConnected(), 10000);
        QCOMPARE(QSettings().value(QStringLiteral("serial/port")).toString(),
                 rig.server->devicePath());
        kw::SerialPanel again;
        QCOMPARE(
            again.findChild<QComboBox*>(QStringLiteral("serialPort"))->currentData().toString(),
            rig.server->devicePath());
    }

    void identityReadsAsWords() {
        kw::serial::VirtualRigOptions options;
        options.rig = "soft3d";
        options.speed = 20;
        kwtest::RigHarness rig(options);
        kw::SerialPanel panel;
        QVERIFY(connectPanel(panel, rig.server->devicePath()));
        const QString identity = panel.findChild<QLabel*>(QStringLiteral("rigIdentity"))->text();
        QVERIFY2(!identity.contains(QStringLiteral("proto=")), qPrintable(identity));
        QVERIFY2(identity.contains(QStringLiteral("soft3d-virtual")), qPrintable(identity));
        QVERIFY2(identity.contains(QStringLiteral("Ts 0.1 s (10 Hz)")), qPrintable(identity));
        // Every channel with its range and unit.
        for (const koopman::RigChannel& c : rig.server->endpoint().rig().inputs())
            QVERIFY2(identity.contains(QString::fromStdString(c.name) + QLatin1Char(' ') +
                                       QString::number(c.min, 'g', 6) + QStringLiteral("–") +
                                       QString::number(c.max, 'g', 6) + QLatin1Char(' ') +
                                       QString::fromStdString(c.unit)),
                     qPrintable(identity));
        for (const auto* list :
             {&rig.server->endpoint().rig().pressures(), &rig.server->endpoint().rig().outputs()})
            for (const koopman::RigChannel& c : *list)
                QVERIFY2(identity.contains(QString::fromStdString(c.name)) &&
                             identity.contains(QString::fromStdString(c.unit)),
                         qPrintable(identity));
        // The preview follows the rig: 3 channels in its range [51.2, 102.4].
        const koopman::Matrix u = panel.previewExcitation();
        QCOMPARE(u.cols(), koopman::Index(3));
        QVERIFY(u.maxCoeff() <= 102.4 && u.minCoeff() >= 51.2);
    }

    void aSessionThatDoesNotFitTheRigDisablesStartBeforeAnythingIsSent() {
        QTemporaryDir dir;
        const QString other = dir.filePath(QStringLiteral("soft2d-session"));
        {
            kw::serial::VirtualRigOptions options;
            options.speed = 20;
            kwtest::RigHarness rig2d(options); // a session of the one-chamber arm
            kw::serial::RecordingPlan plan = rig2d.plan(0.5, 3.0, 0);
            plan.session = other.toStdString();
            QVERIFY(rig2d.record(plan));
            QVERIFY(rig2d.recorder->outcome().complete);
        }
        kw::serial::VirtualRigOptions options;
        options.rig = "soft3d";
        options.speed = 20;
        kwtest::RigHarness rig(options);
        kw::SerialPanel panel;
        panel.setSessionFolder(other);
        QVERIFY(connectPanel(panel, rig.server->devicePath()));
        QTRY_VERIFY(!panel.startBlocker().isEmpty());
        QVERIFY(!button(panel, "serialStart")->isEnabled());
        const QString shown =
            panel.findChild<QLabel*>(QStringLiteral("serialStartBlocker"))->text();
        QVERIFY2(shown.contains(QStringLiteral("does not fit the rig")) &&
                     shown.contains(QStringLiteral("inputs")),
                 qPrintable(shown));
        QTest::mouseClick(button(panel, "serialStart"), Qt::LeftButton); // disabled: nothing
        QTest::qWait(300);
        QCOMPARE(count(rig.log(), "rx", koopman::protocol::MessageKind::Start), std::size_t(0));
        QCOMPARE(count(rig.log(), "rx", koopman::protocol::MessageKind::Update), std::size_t(0));
        QVERIFY(panel.isConnected());
        // The cure is one click away: New session points at a folder beside this one, named
        // after the rig, and Start is offered.
        QPushButton* fresh = button(panel, "serialNewSession");
        QVERIFY(fresh->isVisibleTo(&panel));
        QTest::mouseClick(fresh, Qt::LeftButton);
        const QString proposed =
            dir.filePath(QStringLiteral("soft3d-virtual-recordings")); // RIG name=
        QCOMPARE(panel.findChild<QLineEdit*>(QStringLiteral("serialSession"))->text(), proposed);
        QVERIFY2(panel.startBlocker().isEmpty(), qPrintable(panel.startBlocker()));
        QVERIFY(!fresh->isVisibleTo(&panel));
        QTRY_VERIFY(button(panel, "serialStart")->isEnabled());
        // A new folder fits any rig: Start is offered.
        panel.setSessionFolder(dir.filePath(QStringLiteral("soft3d-session")));
        QVERIFY(panel.startBlocker().isEmpty());
        QTRY_VERIFY(button(panel, "serialStart")->isEnabled());
    }

    // THE test of issue 13's serial item.
    void recordsTwoRunsInARowWithoutReconnectingAsRec01AndRec02() {
        kw::serial::VirtualRigOptions options;
        options.rig = "soft3d";
        options.speed = 20;
        kwtest::RigHarness rig(options);
        const QString folder = rig.dir.filePath(QStringLiteral("panel-session"));
        kw::SerialPanel panel;
        panel.resize(420, 900);
        panel.show();
        panel.setSessionFolder(folder);
        QSignalSpy connection(&panel, &kw::SerialPanel::connectionChanged);
        QVERIFY(connectPanel(panel, rig.server->devicePath()));
        panel.findChild<QDoubleSpinBox*>(QStringLiteral("serialDuration"))
            ->setValue(2.0); // 20 samples
        QSignalSpy recorded(&panel, &kw::SerialPanel::runRecorded);
        QPushButton* start = button(panel, "serialStart");
        QPushButton* stop = button(panel, "serialStop");
        auto* run = panel.findChild<QLineEdit*>(QStringLiteral("serialRun"));
        QCOMPARE(run->text(), QStringLiteral("rec-01"));
        QTRY_VERIFY_WITH_TIMEOUT(start->isEnabled(), 5000);
        const QRect startAt = start->geometry(), stopAt = stop->geometry();

        QTest::mouseClick(start, Qt::LeftButton);
        QVERIFY(panel.isRecording());
        QCOMPARE(start->geometry(), startAt); // nothing moves while recording
        QCOMPARE(stop->geometry(), stopAt);
        QVERIFY(stop->isEnabled());
        QTRY_COMPARE_WITH_TIMEOUT(recorded.count(), 1, 10000);
        QCOMPARE(recorded.at(0).at(1).toString(), QStringLiteral("rec-01"));
        QCOMPARE(recorded.at(0).at(2).toBool(), true);
        // Still connected, ready again, and the next free name proposed.
        QTRY_VERIFY_WITH_TIMEOUT(start->isEnabled(), 5000);
        QCOMPARE(run->text(), QStringLiteral("rec-02"));
        QVERIFY(panel.isConnected());

        QTest::mouseClick(start, Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(recorded.count(), 2, 10000);
        QCOMPARE(recorded.at(1).at(1).toString(), QStringLiteral("rec-02"));
        QCOMPARE(recorded.at(1).at(2).toBool(), true);
        QTRY_VERIFY_WITH_TIMEOUT(start->isEnabled(), 5000);
        QCOMPARE(run->text(), QStringLiteral("rec-03"));
        QCOMPARE(start->geometry(), startAt);

        // Never disconnected: one connection, one handshake, two runs.
        QVERIFY(panel.isConnected());
        QCOMPARE(connection.count(), 1);
        QCOMPARE(connection.at(0).at(0).toBool(), true);
        const auto log = rig.log();
        QCOMPARE(count(log, "rx", koopman::protocol::MessageKind::Hello), std::size_t(1));
        QCOMPARE(count(log, "rx", koopman::protocol::MessageKind::Start), std::size_t(2));

        // Both runs complete, every sample there.
        const koopman::Session s = koopman::loadSession(folder.toStdString());
        QCOMPARE(s.runs.size(), std::size_t(2));
        QCOMPARE(QString::fromStdString(s.runs[0].name), QStringLiteral("rec-01"));
        QCOMPARE(QString::fromStdString(s.runs[1].name), QStringLiteral("rec-02"));
        const nlohmann::json json = sessionJson(folder);
        for (int r = 0; r < 2; ++r) {
            QCOMPARE(s.runs[r].samples(), koopman::Index(20));
            QVERIFY(s.runs[r].gaps.empty());
            const nlohmann::json rec = json["runs"][r]["recording"];
            QCOMPARE(rec["complete"].get<bool>(), true);
            QCOMPARE(rec["received"].get<int>(), 20);
            QCOMPARE(rec["dropped"].get<int>(), 0);
            QCOMPARE(s.runs[r].t(19), 1.9); // k = 0 … 19 of each run's own clock
            // Each run its own excitation: the seed moves on after a complete run.
            QCOMPARE(json["runs"][r]["excitation"]["seed"].get<int>(), r);
        }
        QVERIFY(s.runs[0].u != s.runs[1].u);
        QCOMPARE(panel.findChild<QSpinBox*>(QStringLiteral("serialSeed"))->value(), 2);
    }

    void emergencyStopSaysWhatHappenedInRed() {
        kw::SerialPanel idle;
        idle.emergencyStop(); // no rig: said so, in red
        QVERIFY2(statusText(idle).contains(QStringLiteral("no rig connected")),
                 qPrintable(statusText(idle)));
        QVERIFY(idle.findChild<QLabel*>(QStringLiteral("serialStatus"))
                    ->styleSheet()
                    .contains(QStringLiteral("#b00020")));

        kw::serial::VirtualRigOptions options;
        options.speed = 1; // real time: the 60 s run is still going when we stop it
        kwtest::RigHarness rig(options);
        kw::SerialPanel panel;
        panel.resize(380, 420); // the Serial dock's size at 1366x768
        panel.show();
        panel.setSessionFolder(rig.dir.filePath(QStringLiteral("estop-session")));
        QVERIFY(connectPanel(panel, rig.server->devicePath()));
        QSignalSpy recorded(&panel, &kw::SerialPanel::runRecorded);
        QTRY_VERIFY_WITH_TIMEOUT(button(panel, "serialStart")->isEnabled(), 5000);
        QTest::mouseClick(button(panel, "serialStart"), Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(
            panel.findChild<QCustomPlot*>(QStringLiteral("liveDuties"))->graph(1)->dataCount() >= 3,
            5000);
        QTest::mouseClick(button(panel, "emergencyStop"), Qt::LeftButton);
        QVERIFY2(statusText(panel).startsWith(QStringLiteral("EMERGENCY STOP")),
                 qPrintable(statusText(panel)));
        QVERIFY(statusText(panel).contains(QStringLiteral("SAFE sent")));
        QTRY_VERIFY_WITH_TIMEOUT(
            statusText(panel).contains(QStringLiteral("rig acknowledged (STOPPED)")), 3000);
        QVERIFY(panel.findChild<QLabel*>(QStringLiteral("serialStatus"))
                    ->styleSheet()
                    .contains(QStringLiteral("#b00020")));
        QTRY_COMPARE_WITH_TIMEOUT(recorded.count(), 1, 3000);
        QCOMPARE(recorded.at(0).at(2).toBool(), false); // kept, incomplete
        QVERIFY(panel.isConnected());                   // the rig is safe and still there
        auto* red = panel.findChild<QLabel*>(QStringLiteral("serialStatus"));
        QVERIFY2(red->heightForWidth(red->width()) <= red->height(), // the whole line is seen
                 qPrintable(QStringLiteral("%1 px needed, %2 px high at %3 px wide")
                                .arg(red->heightForWidth(red->width()))
                                .arg(red->height())
                                .arg(red->width())));
        QVERIFY(count(rig.log(), "rx", koopman::protocol::MessageKind::Safe) >= 1);
    }

    void livePlotsAreOnScreenAt1366x768() {
        kw::PluginRegistry registry;
        kw::MainWindow window(registry);
        window.resize(1366, 768);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        auto* dock = window.findChild<QDockWidget*>(QStringLiteral("serialDock"));
        QVERIFY(dock);
        dock->show();
        dock->raise();
        QTest::qWait(50);
        auto* scroll = qobject_cast<QScrollArea*>(dock->widget());
        QVERIFY(scroll);
        const QRect viewport = scroll->viewport()->rect();
        auto* panel = window.findChild<kw::SerialPanel*>(QStringLiteral("serialPanel"));
        QVERIFY(panel);
        QVERIFY2(panel->height() <= viewport.height(),
                 qPrintable(QStringLiteral("panel %1 px in a %2 px dock")
                                .arg(panel->height())
                                .arg(viewport.height())));
        // Once the status line has text (a word-wrapped label: the layout then answers the
        // scroll area's heightForWidth from preferred heights), the panel still fits: it
        // grew to 496 px in a 412 px dock under Xvfb before.
        auto* status = panel->findChild<QLabel*>(QStringLiteral("serialStatus"));
        QVERIFY(status);
        status->setText(QStringLiteral("Connected to /dev/pts/0."));
        QTest::qWait(50);
        QVERIFY2(panel->height() <= scroll->viewport()->height() &&
                     !scroll->verticalScrollBar()->isVisible(),
                 qPrintable(QStringLiteral("with a status line: panel %1 px in a %2 px dock")
                                .arg(panel->height())
                                .arg(scroll->viewport()->height())));
        // Start shows the live page: its plots are on screen with the buttons above them.
        auto* pages = panel->findChild<QTabWidget*>(QStringLiteral("serialPages"));
        pages->setCurrentIndex(pages->count() - 1);
        QTest::qWait(20);
        for (const char* name : {"liveDuties", "livePressures", "liveOutputs"}) {
            auto* plot = panel->findChild<QCustomPlot*>(QLatin1String(name));
            QVERIFY(plot && plot->isVisible());
            const QRect at(plot->mapTo(scroll->viewport(), QPoint(0, 0)), plot->size());
            QVERIFY2(viewport.contains(at),
                     qPrintable(QStringLiteral("plot at y %1..%2, viewport %3 high")
                                    .arg(at.top())
                                    .arg(at.bottom())
                                    .arg(viewport.height())));
            QVERIFY2(plot->height() >= 70,
                     qPrintable(
                         QStringLiteral("%1: %2 px").arg(QLatin1String(name)).arg(plot->height())));
        }
        // The buttons are not clipped.
        for (const char* name : {"serialStart", "serialStop", "emergencyStop"}) {
            QPushButton* b = button(*panel, name);
            QVERIFY2(b->width() >= b->minimumSizeHint().width(), name);
        }
    }
};

QTEST_MAIN(SerialPanelTest)
#include "SerialPanelTest.moc"
