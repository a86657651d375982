// The Serial panel's live model overlay (issue 14 item 5), offscreen, against the virtual
// soft2d rig on a pty: a KLM fitted on a first recorded run and saved as MODEL.json is chosen,
// a second run is recorded, and the Live page's outputs plot holds the one-step and 10-step
// predictions of koopman::OnlinePredictor run over the recorded file (count, times and
// values), the NRMSE line shows its running NRMSE; a model whose output channel or Ts is not
// the rig's is refused with the channel named; the fit selected in the main window's Results
// table is offered as a model too.
#include "GuiFixture.h"
#include "RigHarness.h"

#include "gui/serial/ModelChooser.h"
#include "gui/serial/SerialPanel.h"
#include "koopman/data/SessionIo.h"
#include "koopman/evaluation/OnlinePredictor.h"
#include "koopman/evaluation/SavedModel.h"
#include "koopman/rigs/RigSession.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QSettings>
#include <QSignalSpy>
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

} // namespace

class ModelOverlayTest : public QObject {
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

    void drawsTheModelsPredictionsWhileRecording() {
        kw::serial::VirtualRigOptions options;
        options.speed = 20;
        kwtest::RigHarness rig(options);
        const QString folder = rig.dir.filePath(QStringLiteral("overlay-session"));
        kw::SerialPanel panel;
        panel.setModelPlugins(plugins_->lookup());
        panel.resize(420, 900);
        panel.show();
        panel.setSessionFolder(folder);
        panel.findChild<QComboBox*>(QStringLiteral("serialPort"))
            ->setCurrentText(rig.server->devicePath());
        QTest::mouseClick(panel.findChild<QPushButton*>(QStringLiteral("serialConnect")),
                          Qt::LeftButton);
        QVERIFY(QTest::qWaitFor([&] { return panel.isConnected(); }, 10000));
        auto* duration = panel.findChild<QDoubleSpinBox*>(QStringLiteral("serialDuration"));
        auto* start = panel.findChild<QPushButton*>(QStringLiteral("serialStart"));
        QSignalSpy recorded(&panel, &kw::SerialPanel::runRecorded);

        // A first run to fit on: 40 s, 400 samples.
        duration->setValue(40.0);
        QTRY_VERIFY_WITH_TIMEOUT(start->isEnabled(), 5000);
        QTest::mouseClick(start, Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(recorded.count(), 1, 20000);
        koopman::Session session = koopman::loadSessionFolder(folder.toStdString());
        koopman::FitRequest request;
        request.config.model = "linear";
        request.config.basis = "monomial";
        request.config.delays = 1;
        request.config.basisParams = {{"degree", 2}};
        const koopman::FitOutcome fit = koopman::runFit(session, request, plugins_->lookup());
        const nlohmann::json savedJson = koopman::savedModelJson(fit, session, "test");
        const QString modelFile = rig.dir.filePath(QStringLiteral("MODEL.json"));
        writeJson(modelFile, savedJson);

        // Chosen, it fits the rig: no problem shown.
        auto* chooser = panel.findChild<kw::ModelChooser*>(QStringLiteral("overlayChooser"));
        QVERIFY(chooser);
        chooser->chooseFile(modelFile);
        auto* problem = panel.findChild<QLabel*>(QStringLiteral("overlayProblem"));
        auto* nrmse = panel.findChild<QLabel*>(QStringLiteral("overlayNrmse"));
        QVERIFY2(problem->text().isEmpty(), qPrintable(problem->text()));
        QCOMPARE(chooser->horizon(), 10);

        // The second run, drawn with the model's predictions.
        duration->setValue(6.0); // 60 samples
        QTRY_VERIFY_WITH_TIMEOUT(start->isEnabled(), 5000);
        QTest::mouseClick(start, Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(recorded.count(), 2, 20000);
        session = koopman::loadSessionFolder(folder.toStdString());
        const koopman::Run* run = nullptr;
        for (const koopman::Run& r : session.runs)
            if (r.name == recorded.at(1).at(1).toString().toStdString())
                run = &r;
        QVERIFY(run && run->t.size() == 60);

        // The core predictor over the recorded file: the independent computation.
        koopman::OnlinePredictor expected(
            koopman::loadSavedModelFile(modelFile.toStdString(), plugins_->lookup()), 10);
        std::vector<std::pair<double, koopman::Vector>> one, ahead;
        koopman::OnlinePrediction last;
        for (koopman::Index k = 0; k < run->t.size(); ++k) {
            last = expected.push(run->u.row(k).transpose(), run->y.row(k).transpose());
            if (last.oneStep)
                one.emplace_back(run->t(k), *last.oneStep);
            if (last.hStep)
                ahead.emplace_back(run->t(k), *last.hStep);
        }
        QCOMPARE(one.size(), std::size_t(60 - 2));    // k = d+1 … K−1, d = 1
        QCOMPARE(ahead.size(), std::size_t(60 - 11)); // k = d+h … K−1

        auto* outputs = panel.findChild<QCustomPlot*>(QStringLiteral("liveOutputs"));
        const QString name = QString::fromStdString(session.outputs.front().name);
        QCPGraph* oneGraph = graphNamed(outputs, name + QStringLiteral(" one-step"));
        QCPGraph* aheadGraph = graphNamed(outputs, name + QStringLiteral(" 10-step"));
        QVERIFY(oneGraph && aheadGraph);
        QTRY_COMPARE_WITH_TIMEOUT(aheadGraph->dataCount(), int(ahead.size()), 5000);
        QCOMPARE(oneGraph->dataCount(), int(one.size()));
        QVERIFY(outputs->legend->visible());
        const auto same = [](QCPGraph* g,
                             const std::vector<std::pair<double, koopman::Vector>>& e) {
            for (int i = 0; i < g->dataCount(); ++i) {
                const auto p = g->data()->at(i);
                const double want = e[std::size_t(i)].second(0);
                if (std::abs(p->key - e[std::size_t(i)].first) > 1e-9 ||
                    std::abs(p->value - want) > 1e-9 * std::max(1.0, std::abs(want)))
                    return false;
            }
            return true;
        };
        QVERIFY(same(oneGraph, one));
        QVERIFY(same(aheadGraph, ahead));

        // The running NRMSE line: both numbers finite and the core's.
        const QString text = nrmse->text();
        qInfo("model_overlay: %d one-step and %d 10-step points drawn; %s", oneGraph->dataCount(),
              aheadGraph->dataCount(), qPrintable(text));
        const QRegularExpression re(QStringLiteral("one-step ([0-9.e+-]+) · 10-step ([0-9.e+-]+)"));
        const auto m = re.match(text);
        QVERIFY2(m.hasMatch(), qPrintable(text));
        QVERIFY(last.oneStepNrmse[0] && last.hStepNrmse[0]);
        QCOMPARE(m.captured(1), QString::number(*last.oneStepNrmse[0], 'g', 3));
        QCOMPARE(m.captured(2), QString::number(*last.hStepNrmse[0], 'g', 3));
        QVERIFY(std::isfinite(m.captured(1).toDouble()) && std::isfinite(m.captured(2).toDouble()));

        // A model fitted on another output channel is refused, the channel named; so is
        // another sample period; "None" clears the refusal.
        nlohmann::json renamed = savedJson;
        const std::string wrong = "bend";
        bool changed = false;
        for (const char* key : {"outputs", "output_channels"})
            if (renamed.contains(key) && renamed[key].is_array() && !renamed[key].empty()) {
                auto& first = renamed[key][0];
                if (first.is_object())
                    first["name"] = wrong;
                else
                    first = wrong;
                changed = true;
            }
        QVERIFY2(changed, qPrintable(QString::fromStdString(savedJson.dump().substr(0, 400))));
        const QString renamedFile = rig.dir.filePath(QStringLiteral("MODEL-bend.json"));
        writeJson(renamedFile, renamed);
        chooser->chooseFile(renamedFile);
        // Said where the model is chosen (the Excitation page) and above the live plots.
        QVERIFY2(!problem->isHidden() && problem->text().contains(QStringLiteral("'bend'")) &&
                     problem->text().contains(name) &&
                     problem->text().contains(QStringLiteral("output channel 1")),
                 qPrintable(problem->text()));
        QVERIFY2(nrmse->text().contains(QStringLiteral("'bend'")), qPrintable(nrmse->text()));
        QVERIFY(!graphNamed(outputs, name + QStringLiteral(" one-step")));

        nlohmann::json slower = savedJson;
        slower["sample_period"] = 0.2;
        const QString slowerFile = rig.dir.filePath(QStringLiteral("MODEL-slow.json"));
        writeJson(slowerFile, slower);
        chooser->chooseFile(slowerFile);
        QVERIFY2(problem->text().contains(QStringLiteral("sample period")),
                 qPrintable(problem->text()));

        // The fit selected in the main window, offered without a file: chosen, it draws the
        // next run; withdrawn (no fit selected), the chooser falls back to None.
        const koopman::PluginLookup lookup = plugins_->lookup();
        panel.offerFittedModel(
            QStringLiteral("Selected fit: linear monomial"),
            [savedJson, lookup] { return koopman::loadSavedModel(savedJson, lookup); });
        auto* combo = panel.findChild<QComboBox*>(QStringLiteral("overlayModel"));
        QVERIFY(combo->findText(QStringLiteral("Selected fit: linear monomial")) >= 0);
        chooser->chooseFitted();
        QVERIFY2(problem->text().isEmpty(), qPrintable(problem->text()));
        duration->setValue(2.0); // 20 samples: 18 one-step and 9 ten-step points
        QTRY_VERIFY_WITH_TIMEOUT(start->isEnabled(), 5000);
        QTest::mouseClick(start, Qt::LeftButton);
        QTRY_COMPARE_WITH_TIMEOUT(recorded.count(), 3, 20000);
        QTRY_VERIFY_WITH_TIMEOUT(
            graphNamed(outputs, name + QStringLiteral(" 10-step")) &&
                graphNamed(outputs, name + QStringLiteral(" 10-step"))->dataCount() == 9,
            5000);
        QCOMPARE(graphNamed(outputs, name + QStringLiteral(" one-step"))->dataCount(), 18);
        panel.offerFittedModel(QString(), nullptr);
        QCOMPARE(combo->findText(QStringLiteral("Selected fit: linear monomial")), -1);
        QCOMPARE(chooser->modelFile(), QString());

        chooser->chooseNone();
        QVERIFY(problem->text().isEmpty() && problem->isHidden());
        QVERIFY2(nrmse->text().startsWith(QStringLiteral("No model")), qPrintable(nrmse->text()));
    }

    void offersTheFitSelectedInTheMainWindow() {
        kw::MainWindow window(*plugins_);
        koopman::SimulationPlan plan = koopman::defaultSimulationPlan("soft2d");
        plan.samples = 300;
        plan.split = 250;
        auto session = std::make_shared<const koopman::Session>(koopman::simulateSession(plan));
        koopman::FitRequest request;
        request.config.model = "linear";
        request.config.basis = "monomial";
        request.config.delays = 1;
        request.config.basisParams = {{"degree", 2}};
        auto outcome = std::make_shared<const koopman::FitOutcome>(
            koopman::runFit(*session, request, plugins_->lookup()));
        kw::ResultSource source;
        source.session = session;
        source.name = QStringLiteral("sim");
        window.resultsPanel()->addFit(outcome, source, true);
        auto* combo = window.findChild<QComboBox*>(QStringLiteral("overlayModel"));
        QVERIFY(combo);
        const QString label = QStringLiteral("Selected fit: linear monomial ρ=2 d=1");
        QTRY_VERIFY_WITH_TIMEOUT(combo->findText(label) >= 0, 2000);
        auto* chooser = window.findChild<kw::ModelChooser*>(QStringLiteral("overlayChooser"));
        chooser->chooseFitted();
        auto* problem = window.findChild<QLabel*>(QStringLiteral("overlayProblem"));
        QVERIFY2(problem->text().isEmpty(), qPrintable(problem->text()));
        QCOMPARE(combo->currentText(), label);
        // No row selected any more: the entry goes, and the chooser is back at None.
        window.resultsPanel()->clear();
        QTRY_COMPARE_WITH_TIMEOUT(combo->findText(label), -1, 2000);
        QCOMPARE(chooser->modelFile(), QString());
    }
};

QTEST_MAIN(ModelOverlayTest)
#include "ModelOverlayTest.moc"
