// A workspace reopens exactly as it was left: every field of every panel set to a value
// that is not its default, saved, reopened in a fresh window and compared field by field —
// the session's roles and splits, every model and basis parameter (also one set for another
// model), the sweep grid, the results table row by row with its best marks, its sort and
// selection, and the plots' tab and toggles. A file that is no workspace says so.
#include "gui/MainWindow.h"
#include "gui/Workspace.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/ParameterForm.h"
#include "gui/panels/ParameterWidgets.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "gui/panels/SessionPanel.h"
#include "registry/PluginRegistry.h"

#include "GuiFixture.h"

#include <QCheckBox>
#include <QLineEdit>
#include <QElapsedTimer>
#include <QComboBox>
#include <QHeaderView>
#include <QSignalSpy>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QTabWidget>
#include <QTableView>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <qcustomplot.h>

#include <sys/stat.h>

namespace {

// The table as the user sees it: every cell of every row, in the shown (sorted) order.
QStringList shownRows(const kw::ResultsPanel& results) {
    QStringList rows;
    const QAbstractItemModel* view = results.view()->model();
    for (int r = 0; r < view->rowCount(); ++r) {
        QStringList cells;
        for (int c = 0; c < view->columnCount(); ++c)
            cells << view->index(r, c).data().toString();
        rows << cells.join(QLatin1Char('|'));
    }
    return rows;
}

QStringList runsTable(const kw::SessionPanel& session) {
    const auto* table = session.findChild<QTableWidget*>(QStringLiteral("runsTable"));
    QStringList rows;
    for (int r = 0; r < table->rowCount(); ++r) {
        QStringList cells;
        for (int c = 0; c < table->columnCount(); ++c)
            cells << table->item(r, c)->text();
        rows << cells.join(QLatin1Char('|'));
    }
    return rows;
}

// Every input widget under `root` with its value, in creation order: what the user sees.
QStringList widgetStates(const QWidget* root) {
    QStringList states;
    for (const QWidget* w : root->findChildren<QWidget*>()) {
        QString value;
        if (const auto* d = qobject_cast<const QDoubleSpinBox*>(w))
            value = QString::number(d->value(), 'g', 17);
        else if (const auto* i = qobject_cast<const QSpinBox*>(w))
            value = QString::number(i->value());
        else if (const auto* c = qobject_cast<const QComboBox*>(w))
            value = c->currentText();
        else if (const auto* b = qobject_cast<const QAbstractButton*>(w); b && b->isCheckable())
            value = b->isChecked() ? QStringLiteral("on") : QStringLiteral("off");
        else if (const auto* e = qobject_cast<const QLineEdit*>(w); e && !qobject_cast<const QAbstractSpinBox*>(w->parentWidget()))
            value = e->text();
        else if (const auto* t = qobject_cast<const QTabWidget*>(w))
            value = QString::number(t->currentIndex());
        else
            continue;
        states << QStringLiteral("%1 %2 = %3").arg(QString::fromLatin1(w->metaObject()->className()), w->objectName(), value);
    }
    return states;
}

void setParameter(kw::ParameterForm* form, const std::string& id, const nlohmann::json& value) {
    QWidget* w = form->widget(id);
    QVERIFY2(w, id.c_str());
    QVERIFY2(kw::setParameterWidgetValue(w, value), id.c_str());
}

} // namespace

class WorkspaceTest : public QObject {
    Q_OBJECT

    std::unique_ptr<kw::PluginRegistry> registry_;

    static bool waitForJob(kw::MainWindow& window) {
        QSignalSpy spy(&window, &kw::MainWindow::jobFinished);
        return spy.wait(120000);
    }

    // Role and split edited through the Session dock's widgets, as a user does.
    static void editRun(kw::SessionPanel* session, int row, int role, int split) {
        auto* table = session->findChild<QTableWidget*>(QStringLiteral("runsTable"));
        auto* roles = session->findChild<QComboBox*>(QStringLiteral("roleCombo"));
        auto* splits = session->findChild<QSpinBox*>(QStringLiteral("splitSpin"));
        table->setCurrentCell(row, 0);
        roles->setCurrentIndex(role);
        emit roles->activated(role);
        if (split > 0) {
            splits->setValue(split);
            emit splits->editingFinished();
        }
    }

private slots:
    void initTestCase() {
        registry_ = kwtest::loadPlugins();
    }

    void everyFieldSurvivesTheRoundTrip() {
        kw::MainWindow window(*registry_);
        const kw::MainWindow fresh(*registry_);
        QVERIFY(window.openPath(kwtest::pendulumSession()));

        // Session: run-1 split at 900 instead of 1000, run-2 trains instead of testing.
        editRun(window.sessionPanel(), 0, int(koopman::RunRole::Split), 900);
        editRun(window.sessionPanel(), 1, int(koopman::RunRole::Train), 0);
        QCOMPARE(window.sessionPanel()->session().runs[0].split, std::size_t(900));
        QCOMPARE(window.sessionPanel()->session().runs[1].role, koopman::RunRole::Train);

        // Setup: the SSM's order, then a KLM on a Gaussian basis with every parameter changed.
        kw::ModelSetupPanel* setup = window.modelSetupPanel();
        setup->setModel(QStringLiteral("ssm"));
        setParameter(setup->modelParameters(), "order", 3);
        setup->setModel(QStringLiteral("linear"));
        setParameter(setup->modelParameters(), "delays", 2);
        setParameter(setup->modelParameters(), "ridge", 1.25e-7);
        setParameter(setup->modelParameters(), "rollout", "relifted");
        setup->setBasis(QStringLiteral("gaussian"));
        setParameter(setup->basisParameters(), "degree", 7);
        setParameter(setup->basisParameters(), "sigma", 0.35);
        setParameter(setup->basisParameters(), "seed", 42);
        // The run's own parameters: an h-step horizon and a memory limit (GiB).
        setParameter(setup->runParameters(), "horizon", 5);
        setParameter(setup->runParameters(), "max_memory", 3.5);
        setup->setSweepBases({QStringLiteral("monomial"), QStringLiteral("hermite")});
        setup->setSweepModels({QStringLiteral("linear")});
        setup->setSweepDegrees(2, 3);
        setup->setSweepDelays(1, 2);
        auto* validation = setup->findChild<QDoubleSpinBox*>(QStringLiteral("sweepValidation"));
        QVERIFY(validation);
        validation->setValue(0.3);

        // Results: a fit, a sweep (8 cells + 2 SSM baselines), another fit.
        window.runFit();
        QVERIFY(waitForJob(window));
        window.runSweep();
        QVERIFY(waitForJob(window));
        setParameter(setup->modelParameters(), "rollout", "lifted");
        window.runFit();
        QVERIFY(waitForJob(window));
        setParameter(setup->modelParameters(), "rollout", "relifted");
        kw::ResultsPanel* results = window.resultsPanel();
        QCOMPARE(results->rowCount(), 12);
        QVERIFY(results->lastSweep());
        int best = 0;
        for (const kw::ResultEntry& e : results->entries())
            best += e.cell && e.cell->best ? 1 : 0;
        QVERIFY(best > 0);
        auto* baseline = setup->findChild<QCheckBox*>(QStringLiteral("sweepBaseline"));
        QVERIFY(baseline);
        baseline->setChecked(false); // after the sweep: its results keep their baselines

        // Sorted by prediction NRMSE, largest first; the third and fifth rows shown selected
        // (two cells compared, as a user ctrl+clicks them).
        results->view()->sortByColumn(kw::ResultsPanel::Prediction, Qt::DescendingOrder);
        results->view()->selectRow(2);
        results->view()->selectionModel()->select(
            results->view()->model()->index(4, 0),
            QItemSelectionModel::Select | QItemSelectionModel::Rows);
        QVERIFY(results->selected());
        QCOMPARE(results->selectedEntries().size(), std::size_t(2));
        QVERIFY(results->state()["selected"].is_array());
        results->view()->setColumnWidth(kw::ResultsPanel::Prediction, 217); // dragged wider
        // Plots: the prediction bars' tab, modeling traces, residuals.
        window.plotsPanel()->tabs()->setCurrentIndex(2);
        window.plotsPanel()->setTraceRole(koopman::PartRole::Train);
        window.plotsPanel()
            ->findChild<QCheckBox*>(QStringLiteral("residualCheck"))
            ->setChecked(true);

        // Every saved field differs from a fresh window's: the test changes them all.
        const nlohmann::json setupState = setup->state();
        const nlohmann::json freshSetup = fresh.modelSetupPanel()->state();
        for (const char* key : {"model", "basis"})
            QVERIFY2(setupState[key] != freshSetup[key], key);
        for (const char* key :
             {"bases", "models", "degrees", "delays", "baseline", "validation_fraction"})
            QVERIFY2(setupState["sweep"][key] != freshSetup["sweep"][key], key);
        for (const auto& [kind, id] :
             {std::pair{"model", "linear"}, std::pair{"basis", "gaussian"}}) {
            const kw::PluginEntry* plugin = registry_->entry(kind, id);
            QVERIFY(plugin);
            const std::string params = std::string(kind) + "_params";
            QCOMPARE(setupState[params].size(), plugin->metadata.parameters.size());
            for (const koopman::ParameterSpec& p : plugin->metadata.parameters)
                QVERIFY2(setupState[params][p.id] != p.defaultValue, p.id.c_str());
        }
        QCOMPARE(setupState["remembered"]["model_params"]["order"], nlohmann::json(3));
        QCOMPARE(setupState["run_params"].size(), setup->runParameters()->parameters().size());
        for (const koopman::ParameterSpec& p : setup->runParameters()->parameters())
            QVERIFY2(setupState["run_params"][p.id] != p.defaultValue, p.id.c_str());
        const nlohmann::json plotsState = window.plotsPanel()->state();
        const nlohmann::json freshPlots = fresh.plotsPanel()->state();
        for (const char* key : {"tab", "traces", "residual"})
            QVERIFY2(plotsState[key] != freshPlots[key], key);

        QTemporaryDir dir;
        const QString path = dir.filePath("study.kwworkspace");
        QCOMPARE(window.saveWorkspace(path), QString());

        kw::MainWindow reopened(*registry_);
        QCOMPARE(reopened.openWorkspace(path), QString());

        // Session, roles and splits.
        QCOMPARE(reopened.sessionPanel()->state(), window.sessionPanel()->state());
        QCOMPARE(runsTable(*reopened.sessionPanel()), runsTable(*window.sessionPanel()));
        QCOMPARE(reopened.sessionPanel()->session().runs[0].split, std::size_t(900));
        QCOMPARE(reopened.sessionPanel()->session().runs[1].role, koopman::RunRole::Train);

        // Setup: every parameter and the sweep grid, and the requests they make.
        kw::ModelSetupPanel* again = reopened.modelSetupPanel();
        QCOMPARE(again->state(), setupState);
        // Widget by widget, as the user sees the docks.
        QCOMPARE(widgetStates(again), widgetStates(setup));
        QCOMPARE(widgetStates(reopened.plotsPanel()), widgetStates(window.plotsPanel()));
        QCOMPARE(widgetStates(reopened.sessionPanel()), widgetStates(window.sessionPanel()));
        QCOMPARE(again->fitRequest().config.toJson(), setup->fitRequest().config.toJson());
        QCOMPARE(koopman::toJson(again->sweepRequest()), koopman::toJson(setup->sweepRequest()));
        QCOMPARE(again->fitRequest().config.ridge, 1.25e-7);
        QCOMPARE(again->fitRequest().horizon, 5);
        QCOMPARE(again->fitRequest().maxMemoryBytes, 3.5 * 1024.0 * 1024.0 * 1024.0);
        QCOMPARE(again->sweepRequest().horizon, 5);
        QCOMPARE(again->sweepRequest().maxMemoryBytes, 3.5 * 1024.0 * 1024.0 * 1024.0);
        QCOMPARE(again->fitRequest().config.basisParams.value("sigma", 0.0), 0.35);
        QCOMPARE(again->labelText(QStringLiteral("basisDim")),
                 setup->labelText(QStringLiteral("basisDim")));
        again->setModel(QStringLiteral("ssm")); // the order set for the SSM came back too
        QCOMPARE(kw::parameterWidgetValue(again->modelParameters()->widget("order")),
                 nlohmann::json(3));

        // Results: every cell of every row in the shown order, the sort, the selection.
        QCOMPARE(reopened.resultsPanel()->rowCount(), results->rowCount());
        QCOMPARE(shownRows(*reopened.resultsPanel()), shownRows(*results));
        QCOMPARE(reopened.resultsPanel()->view()->horizontalHeader()->sortIndicatorSection(),
                 int(kw::ResultsPanel::Prediction));
        QCOMPARE(reopened.resultsPanel()->view()->horizontalHeader()->sortIndicatorOrder(),
                 Qt::DescendingOrder);
        QCOMPARE(reopened.resultsPanel()->state()["selected"], results->state()["selected"]);
        QCOMPARE(reopened.resultsPanel()->selectedEntries().size(), std::size_t(2));
        // The row the analysis tabs show is the one they showed, the columns as wide.
        const auto rowOf = [](const kw::ResultsPanel& panel) {
            return panel.selected() - panel.entries().data();
        };
        QCOMPARE(rowOf(*reopened.resultsPanel()), rowOf(*results));
        QCOMPARE(reopened.resultsPanel()->view()->columnWidth(kw::ResultsPanel::Prediction), 217);
        QVERIFY(reopened.resultsPanel()->lastSweep());
        QCOMPARE(reopened.resultsPanel()->lastSweep()->toJson(), results->lastSweep()->toJson());

        // Plots: tab, role, residual, and the bar charts of the restored sweep.
        QCOMPARE(reopened.plotsPanel()->state(), plotsState);
        QVERIFY(reopened.plotsPanel()->predictionBars()->plottableCount() > 0);
        QCOMPARE(reopened.plotsPanel()->predictionBars()->plottableCount(),
                 window.plotsPanel()->predictionBars()->plottableCount());
    }

    void aFileThatIsNoWorkspaceSaysSo() {
        kw::MainWindow window(*registry_);
        const QString session = kwtest::pendulumSession() + QStringLiteral("/session.json");
        const QString error = window.openWorkspace(session);
        QVERIFY2(error.startsWith(session + QStringLiteral(" is not a Koopman workspace")),
                 qPrintable(error));
        QVERIFY2(error.contains(QStringLiteral("\"koopman-session\"")), qPrintable(error));
        const QString csv = QString::fromStdString(
            (kwtest::dataDir() / "conformance" / "excite-m3-T3-seed42.csv").string());
        const QString notJson = window.openWorkspace(csv);
        QVERIFY2(notJson.contains(QStringLiteral("is not a Koopman workspace (it is not JSON)")),
                 qPrintable(notJson));
        QVERIFY(!window.sessionPanel()->hasSession());
    }

    // Under Xvfb a workspace saved as "walk.kwspace" did not open from the command line
    // ("not a session"): a workspace is known by its content, not by its name.
    void aWorkspaceOpensWhateverItsNameEndsIn() {
        QTemporaryDir dir;
        const QString saved = dir.filePath(QStringLiteral("walk.kwspace"));
        {
            kw::MainWindow window(*registry_);
            QVERIFY(window.openPath(kwtest::pendulumSession()));
            QCOMPARE(window.saveWorkspace(saved), QString());
        }
        QVERIFY(QFile::copy(saved, dir.filePath(QStringLiteral("study.json"))));
        for (const QString& path : {saved, dir.filePath(QStringLiteral("study.json"))}) {
            kw::MainWindow window(*registry_);
            QVERIFY2(window.openPath(path), qPrintable(path));
            QVERIFY(window.sessionPanel()->hasSession());
            QCOMPARE(QString::fromStdString(window.sessionPanel()->session().name),
                     QStringLiteral("pendulum-conformance"));
        }
        QVERIFY(kw::workspace::looksLikeWorkspace(saved));
        QVERIFY(!kw::workspace::looksLikeWorkspace(kwtest::pendulumSession() +
                                                  QStringLiteral("/session.json")));
        QVERIFY(!kw::workspace::looksLikeWorkspace(kwtest::pendulumSession())); // a folder
        // A name typed without a suffix gets the one the Open dialog filters on.
        QCOMPARE(kw::workspace::withSuffix(QStringLiteral("/a/study")),
                 QStringLiteral("/a/study.kwworkspace"));
        QCOMPARE(kw::workspace::withSuffix(QStringLiteral("/a/study.json")),
                 QStringLiteral("/a/study.json"));
        QCOMPARE(kw::workspace::withSuffix(QString()), QString());
    }

    void aBadFieldIsNamed() {
        kw::MainWindow window(*registry_);
        QVERIFY(window.openPath(kwtest::pendulumSession()));
        window.modelSetupPanel()->setModel(QStringLiteral("linear"));
        window.modelSetupPanel()->setBasis(QStringLiteral("monomial"));
        QTemporaryDir dir;
        const QString path = dir.filePath("bad.kwworkspace");
        QCOMPARE(window.saveWorkspace(path), QString());
        QFile file(path);
        QVERIFY(file.open(QIODevice::ReadOnly));
        nlohmann::json doc = nlohmann::json::parse(file.readAll().toStdString());
        file.close();
        doc["setup"]["basis_params"]["degree"] = 99; // monomial allows 1 … 12
        QVERIFY(file.open(QIODevice::WriteOnly | QIODevice::Truncate));
        file.write(QByteArray::fromStdString(doc.dump()));
        file.close();
        kw::MainWindow other(*registry_);
        const QString error = other.openWorkspace(path);
        QVERIFY2(error.contains(QStringLiteral("setup.basis_params.degree")), qPrintable(error));
        QVERIFY2(error.contains(QStringLiteral("99")), qPrintable(error));
    }

    void hostileWorkspacesGiveOneLineAndNeverBlock() {
        // A FIFO as the workspace, or named by it as the session, blocked the GUI forever.
        kw::MainWindow window(*registry_);
        QTemporaryDir dir;
        const QString fifo = dir.filePath(QStringLiteral("w.kwworkspace"));
        QVERIFY(::mkfifo(qPrintable(fifo), 0600) == 0);
        QElapsedTimer clock;
        clock.start();
        const QString error = window.openWorkspace(fifo);
        QVERIFY2(error.contains(fifo) && error.contains(QStringLiteral("FIFO")), qPrintable(error));
        const QString csvFifo = dir.filePath(QStringLiteral("s.csv"));
        QVERIFY(::mkfifo(qPrintable(csvFifo), 0600) == 0);
        const QString named = dir.filePath(QStringLiteral("named.kwworkspace"));
        QFile file(named);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write(QByteArray::fromStdString(
            nlohmann::json{{"format", "koopman-workspace"},
                           {"version", 2},
                           {"session", {{"path", csvFifo.toStdString()},
                                        {"csv_columns", {{"inputs", {"u"}}, {"outputs", {"y"}}}},
                                        {"runs", nlohmann::json::array()}}},
                           {"setup", nullptr},
                           {"results", nullptr},
                           {"plots", nullptr}}
                .dump()));
        file.close();
        const QString viaSession = window.openWorkspace(named);
        QVERIFY2(viaSession.contains(csvFifo) && viaSession.contains(QStringLiteral("not a regular file")),
                 qPrintable(viaSession));
        QVERIFY(clock.elapsed() < 60000);

        // The committed corpus: one line each, naming the file and the field.
        const auto bad = [](const char* name) {
            return QString::fromStdString((kwtest::dataDir() / "bad" / "workspaces" / name).string());
        };
        const QString notJson = window.openWorkspace(bad("not-json.kwworkspace"));
        QVERIFY2(notJson.contains(QStringLiteral("not-json.kwworkspace is not a Koopman workspace")),
                 qPrintable(notJson));
        const QString version = window.openWorkspace(bad("version-string.kwworkspace"));
        QVERIFY2(version.contains(QStringLiteral("version-string.kwworkspace: field 'version' must be a whole number")),
                 qPrintable(version));
        const QString types = window.openWorkspace(bad("v1-wrong-types.kwworkspace"));
        QVERIFY2(types.contains(QStringLiteral("v1-wrong-types.kwworkspace")) && !types.contains('\n'),
                 qPrintable(types));
        for (const QString& e : {error, viaSession, notJson, version, types})
            QVERIFY2(!e.contains('\n'), qPrintable(e));
    }

    void anUnusableRunIsShownWithItsReason() {
        QTemporaryDir dir;
        const std::filesystem::path folder = dir.filePath(QStringLiteral("s")).toStdString();
        std::filesystem::copy(kwtest::pendulumSession().toStdString(), folder,
                              std::filesystem::copy_options::recursive);
        QFile json(QString::fromStdString((folder / "session.json").string()));
        QVERIFY(json.open(QIODevice::ReadOnly));
        nlohmann::json s = nlohmann::json::parse(json.readAll().toStdString());
        json.close();
        s["runs"].push_back({{"name", "late"}, {"file", "runs/late.csv"}, {"role", "test"}});
        QVERIFY(json.open(QIODevice::WriteOnly | QIODevice::Truncate));
        json.write(QByteArray::fromStdString(s.dump()));
        json.close();
        QFile late(QString::fromStdString((folder / "runs/late.csv").string()));
        QVERIFY(late.open(QIODevice::WriteOnly));
        late.write("t,u1,u2,y\n0,0,0,0\n0.05,1,NaN,1\n");
        late.close();
        kw::MainWindow window(*registry_);
        QVERIFY(window.openPath(QString::fromStdString(folder.string())));
        const auto* table = window.sessionPanel()->findChild<QTableWidget*>(QStringLiteral("runsTable"));
        QVERIFY(table);
        QCOMPARE(table->rowCount(), 3);
        QCOMPARE(table->item(0, 5)->text(), QStringLiteral("ok"));
        const QString status = table->item(2, 5)->text();
        QVERIFY2(status.startsWith(QStringLiteral("unusable: ")) &&
                     status.contains(QStringLiteral("runs/late.csv: run 'late', row 3 (sample 1), column 'u2'")),
                 qPrintable(status));
    }
};

QTEST_MAIN(WorkspaceTest)
#include "WorkspaceTest.moc"
