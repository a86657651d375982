#include "gui/MainWindow.h"

#include "gui/CellSelection.h"
#include "gui/DialogFolders.h"
#include "gui/ReproducePaperAction.h"
#include "gui/ResultsExport.h"
#include "gui/Screenshots.h"
#include "gui/SweepFeedback.h"
#include "gui/ViewMenu.h"
#include "gui/Workspace.h"
#include "gui/panels/AnalysisPanel.h"
#include "gui/panels/ElidedLabel.h"
#include "gui/panels/LogPanel.h"
#include "gui/panels/ModelSetupPanel.h"
#include "gui/panels/PlotsPanel.h"
#include "gui/panels/ResultsPanel.h"
#include "gui/panels/SessionPanel.h"
#include "gui/plots/PlotExport.h"
#ifdef KW_HAVE_SERIAL
#include "gui/FittedModelLink.h"
#include "gui/serial/SerialPanel.h"
#endif
#include "jobs/JobRunner.h"
#include "koopman/data/Part.h"
#include "koopman/data/SessionIo.h"
#include "registry/HostMachineRate.h"
#include "registry/PluginRegistry.h"
#include "report/ReportWriter.h"

#include <QAction>
#include <QCloseEvent>
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QProgressBar>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>
#include <qcustomplot.h>

#include <algorithm>
#include <cmath>

namespace kw {

MainWindow::MainWindow(PluginRegistry& registry, QWidget* parent)
    : QMainWindow(parent), registry_(registry), session_(new SessionPanel(this)),
      setup_(new ModelSetupPanel(registry, this)), results_(new ResultsPanel(this)),
      plots_(new PlotsPanel(this)), analysis_(new AnalysisPanel(this)), log_(new LogPanel(this)), runner_(new JobRunner(registry, 0, this)),
      progress_(new QProgressBar(this)), cancel_(new QPushButton(tr("Cancel"), this)),
      status_(new ElidedLabel(1, this)), sweepFeedback_(new SweepFeedback(this)),
      reproduce_(new ReproducePaperAction(
          registry,
          {progress_, kProgressSteps, cancel_, log_,
           [this](const QString& text, bool isError) { showStatus(text, isError); }},
          this)) {
    setWindowTitle(tr("Koopman Workbench"));
    setCentralWidget(plots_);
    // The analysis of the selected model (docs/analysis.md) is one more tab of the plots.
    plots_->tabs()->addTab(analysis_, tr("Analysis"));
    auto dock = [this](QWidget* w, const QString& title, const QString& name, Qt::DockWidgetArea area) {
        auto* d = new QDockWidget(title, this);
        d->setObjectName(name);
        d->setWidget(w);
        addDockWidget(area, d);
        return d;
    };
    // The Session panel scrolls on a short screen rather than squashing its raw plot; the
    // scroll area is as wide as the runs table's columns need.
    auto* sessionScroll = new QScrollArea(this);
    sessionScroll->setWidget(session_);
    sessionScroll->setWidgetResizable(true);
    sessionScroll->setFrameShape(QFrame::NoFrame);
    sessionScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    const auto fitSessionWidth = [this, sessionScroll] {
        sessionScroll->setMinimumWidth(session_->minimumSizeHint().width() +
                                       sessionScroll->verticalScrollBar()->sizeHint().width());
    };
    fitSessionWidth();
    connect(session_, &SessionPanel::minimumWidthChanged, sessionScroll, fitSessionWidth);
    dock(sessionScroll, tr("Session"), QStringLiteral("sessionDock"), Qt::LeftDockWidgetArea);
    // In a scroll area: the setup grows a row per plugin parameter, and a growing dock
    // would resize the window past the screen.
    auto* setupScroll = new QScrollArea(this);
    setupScroll->setWidget(setup_);
    setupScroll->setWidgetResizable(true);
    setupScroll->setFrameShape(QFrame::NoFrame);
    setupScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    setupScroll->setMinimumWidth(setup_->minimumSizeHint().width() +
                                 setupScroll->verticalScrollBar()->sizeHint().width());
    dock(setupScroll, tr("Model setup"), QStringLiteral("setupDock"), Qt::RightDockWidgetArea);
    auto* resultsDock = dock(results_, tr("Results"), QStringLiteral("resultsDock"), Qt::BottomDockWidgetArea);
    auto* logDock = dock(log_, tr("Log"), QStringLiteral("logDock"), Qt::BottomDockWidgetArea);
    tabifyDockWidget(resultsDock, logDock);
    resultsDock->raise();

#ifdef KW_HAVE_SERIAL
    // Live recording from a rig. The panel's own emergency stop can be tabbed away or the
    // dock closed, so the status bar carries a second one that is always on screen.
    auto* serial = new SerialPanel(this);
    serial_ = serial;
    serial->setObjectName(QStringLiteral("serialPanel"));
    serial->setModelPlugins(registry_.lookup());
    new FittedModelLink(results_, serial, registry_.lookup(), this); // the selected fit, offered
    // In a scroll area: the panel's plots stacked are taller than a screen.
    auto* serialScroll = new QScrollArea(this);
    serialScroll->setWidget(serial);
    serialScroll->setWidgetResizable(true);
    auto* serialDock = dock(serialScroll, tr("Serial"), QStringLiteral("serialDock"), Qt::RightDockWidgetArea);
    tabifyDockWidget(findChild<QDockWidget*>(QStringLiteral("setupDock")), serialDock);
    findChild<QDockWidget*>(QStringLiteral("setupDock"))->raise();
    auto* emergency = new QPushButton(tr("EMERGENCY STOP"), this);
    emergency->setObjectName(QStringLiteral("statusEmergencyStop"));
    emergency->setToolTip(tr("Send SAFE to the rig now (Esc)"));
    emergency->setStyleSheet(QStringLiteral("QPushButton { background: #b00020; color: white; font-weight: bold; }"));
    statusBar()->addPermanentWidget(emergency);
    connect(emergency, &QPushButton::clicked, serial, &SerialPanel::emergencyStop);
    connect(serial, &SerialPanel::message, log_, &LogPanel::info);
    connect(serial, &SerialPanel::runRecorded, this, [this](const QString& folder, const QString& run, bool complete) {
        log_->info(tr("run %1 recorded (%2)").arg(run, complete ? tr("complete") : tr("incomplete")));
        reloadingRecordedRun_ = true;
        openPath(folder); // reload the session with its new run
        reloadingRecordedRun_ = false;
    });
    connect(session_, &SessionPanel::sessionChanged, serial, [this, serial] {
        const QFileInfo source(session_->sourcePath());
        if (source.isDir())
            serial->setSessionFolder(source.absoluteFilePath());
        else if (source.fileName() == QLatin1String("session.json"))
            serial->setSessionFolder(source.absolutePath());
    });
#endif
    cancel_->setObjectName(QStringLiteral("cancelButton"));
    cancel_->setEnabled(false);
    progress_->setMaximumWidth(240);
    statusBar()->addWidget(status_, 1);
    statusBar()->addPermanentWidget(progress_);
    statusBar()->addPermanentWidget(cancel_);
    createMenus();
    connect(reproduce_, &ReproducePaperAction::ended, this, &MainWindow::jobFinished);
    learnMachineRate();

    for (const PluginLoadError& e : registry_.errors())
        log_->warning(tr("plugin skipped: %1: %2").arg(e.path, e.reason));
    log_->info(tr("%1 basis and %2 model plugins loaded")
                   .arg(registry_.entries("basis").size())
                   .arg(registry_.entries("model").size()));

    connect(session_, &SessionPanel::sessionOpened, this, &MainWindow::onSessionOpened);
    connect(session_, &SessionPanel::sessionChanged, this, &MainWindow::onSessionChanged);
    connect(session_, &SessionPanel::errorOccurred, this, &MainWindow::showError);
    connect(session_, &SessionPanel::warningIssued, log_, &LogPanel::warning);
    connect(setup_, &ModelSetupPanel::fitRequested, this, &MainWindow::runFit);
    connect(setup_, &ModelSetupPanel::sweepRequested, this, &MainWindow::runSweep);
    connect(cancel_, &QPushButton::clicked, this, &MainWindow::cancelJob);
    connect(plots_, &PlotsPanel::errorOccurred, log_, &LogPanel::warning);
    connect(analysis_, &AnalysisPanel::errorOccurred, log_, &LogPanel::warning);
    // One selection for the table, the bar charts, the traces and the analysis.
    new CellSelection(results_, plots_, analysis_, [this] { return session_->sharedSession(); },
                      registry_.lookup(), this);
    connect(runner_, &JobRunner::started, this, [this](quint64, const QString& what) {
        cancel_->setEnabled(true);
        sweepTotal_ = 0;
        jobCancelled_ = false;
        progress_->setFormat(QStringLiteral("%p%"));
        progress_->setRange(0, 0);
        showStatus(tr("Running a %1…").arg(what));
        if (what == tr("sweep"))
            sweepFeedback_->start();
    });
    // A sweep's line names the cells running now and weighs its progress by the guard's
    // estimated work per cell, so one large cell does not sit at a cell count's share.
    connect(runner_, &JobRunner::sweepStatus, this,
            [this](quint64, std::shared_ptr<const koopman::SweepStatus> status) {
                sweepTotal_ = status->total;
                sweepFeedback_->update(*status);
            });
    connect(sweepFeedback_, &SweepFeedback::changed, this, [this](const QString& text, double fraction) {
        if (runner_->isStopping()) // "stopping…" stays until the finished cells are in
            return;
        progress_->setRange(0, kProgressSteps);
        progress_->setValue(int(std::lround(kProgressSteps * fraction)));
        showStatus(text);
    });
    connect(runner_, &JobRunner::fitProgress, this,
            [this](quint64, const QString& stage, double fraction) {
                progress_->setRange(0, 1000);
                progress_->setValue(int(1000.0 * fraction));
                showStatus(tr("Running a fit: %1, %2 %").arg(stage).arg(int(100.0 * fraction)));
            });
    connect(runner_, &JobRunner::idle, this, [this] {
        cancel_->setEnabled(false);
        sweepFeedback_->stop();
        if (!jobCancelled_) { // a cancelled job keeps the share it did, not 100 %
            progress_->setRange(0, 1);
            progress_->setValue(1);
        }
        emit jobFinished();
    });
    connect(runner_, &JobRunner::fitFinished, this,
            [this](quint64, std::shared_ptr<const koopman::FitOutcome> outcome) {
                log_->info(tr("fit %1/%2: %3").arg(QString::fromStdString(outcome->config.model),
                                                   QString::fromStdString(outcome->config.basis),
                                                   QString::fromLatin1(koopman::toString(outcome->status))));
                const QString status = QString::fromLatin1(koopman::toString(outcome->status));
                if (outcome->status == koopman::FitStatus::Ok) {
                    showStatus(tr("Fit finished: %1").arg(status));
                } else {
                    // A refused, failed or diverged fit is a result, not a crash: say why.
                    const QString why = outcome->reason.empty() ? status
                                                                : status + QStringLiteral(": ") +
                                                                      QString::fromStdString(outcome->reason);
                    log_->warning(why);
                    showStatus(tr("Fit %1").arg(why), true);
                }
                // A fit of a session closed meanwhile gets its row (named in the Session
                // column) but is not drawn over the session now open.
                results_->addFit(std::move(outcome), jobSource_, jobEpoch_ == sessionEpoch_);
                resultsUnsaved_ = true;
            });
    connect(runner_, &JobRunner::sweepFinished, this,
            [this](quint64, std::shared_ptr<const koopman::SweepResult> result) {
                sweepFeedback_->stop(); // its clock must not overwrite the line below
                const int kept = int(result->cells.size());
                if (result->cancelled) {
                    // What a cancelled sweep finished is kept; the bar shows how far it got.
                    const QString of = sweepTotal_ > 0 ? tr("%1 of %2").arg(kept).arg(sweepTotal_)
                                                       : QString::number(kept);
                    progress_->setRange(0, std::max(1, sweepTotal_));
                    progress_->setValue(sweepTotal_ > 0 ? kept : 0);
                    progress_->setFormat(tr("stopped: %1 cells").arg(of));
                    showStatus(kept > 0 ? tr("Sweep cancelled after %1 s: %2 cells finished, kept in the results")
                                              .arg(result->seconds, 0, 'f', 1)
                                              .arg(of)
                                        : tr("Sweep cancelled before any cell finished"));
                    log_->info(status_->text());
                    if (kept == 0)
                        return; // nothing to show: the previous sweep's rows stay
                } else {
                    showStatus(tr("Sweep finished: %1 cells in %2 s").arg(kept).arg(result->seconds, 0, 'f', 1));
                    log_->info(status_->text());
                }
                results_->setSweep(result, jobSource_);
                resultsUnsaved_ = true;
                if (jobEpoch_ != sessionEpoch_)
                    return; // a sweep of a session closed meanwhile: rows, not figures
                plots_->showSweep(result);
                results_->selectBestSweepCell(); // its traces are drawn off-thread
            });
    connect(runner_, &JobRunner::failed, this, [this](quint64, const QString& message) {
        sweepFeedback_->stop();
        showError(message);
    });
    connect(runner_, &JobRunner::cancelled, this, [this](quint64) {
        jobCancelled_ = true;
        if (runner_->isStopping()) {
            showStatus(tr("Stopping the sweep after the cells running now; the finished cells are kept…"));
            log_->info(tr("sweep cancelled: stopping after the cells running now"));
        } else {
            progress_->setRange(0, 1);
            progress_->setValue(0);
            progress_->setFormat(tr("cancelled"));
            sweepFeedback_->stop();
            showStatus(tr("Cancelled"));
            log_->info(tr("job cancelled"));
        }
    });
    QSettings settings;
    // The first start fills most of the screen; later ones come back as they were left.
    if (const QScreen* screen = QGuiApplication::primaryScreen())
        resize(screen->availableSize() * 0.9);
    restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
    restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
}

MainWindow::~MainWindow() {
    QSettings settings;
    settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
    settings.setValue(QStringLiteral("window/state"), saveState());
}

void MainWindow::showStatus(const QString& text, bool isError) {
    status_->setText(text);
    status_->setToolTip(text);
    status_->setStyleSheet(isError ? QStringLiteral("color: #b00020") : QString());
}

void MainWindow::showError(const QString& message) {
    log_->error(message);
    showStatus(message, true);
}

QString MainWindow::statusText() const { return status_->text(); }

void MainWindow::createMenus() {
    QMenu* file = menuBar()->addMenu(tr("&File"));
    file->addAction(tr("&Open session folder…"), QKeySequence::Open, session_, &SessionPanel::chooseFolder);
    file->addAction(tr("Import &CSV…"), QKeySequence(tr("Ctrl+I")), session_, &SessionPanel::chooseCsv);
    file->addAction(tr("Import .&mat…"), QKeySequence(tr("Ctrl+Shift+I")), session_, &SessionPanel::chooseMat);
    recentMenu_ = file->addMenu(tr("&Recent"));
    refreshRecent();
    file->addSeparator();
    file->addAction(tr("Open &workspace…"), QKeySequence(tr("Ctrl+Shift+O")), this,
                    &MainWindow::chooseWorkspace);
    file->addAction(tr("Save workspace &as…"), QKeySequence(tr("Ctrl+Shift+S")), this, &MainWindow::saveWorkspaceAs);
    file->addSeparator();
    file->addAction(tr("&Quit"), QKeySequence(tr("Ctrl+Q")), this, &QWidget::close);
    QMenu* run = menuBar()->addMenu(tr("&Run"));
    QAction* fit = run->addAction(tr("&Fit"), QKeySequence(Qt::Key_F5), this, &MainWindow::runFit);
    // F5 does what the Fit button does: nothing while the guard would refuse the setup.
    connect(setup_, &ModelSetupPanel::refusalChanged, fit,
            [fit](bool refused) { fit->setEnabled(!refused); });
    fit->setEnabled(!setup_->wouldBeRefused());
    QAction* sweep = run->addAction(tr("&Sweep"), QKeySequence(Qt::Key_F6), this, &MainWindow::runSweep);
    connect(setup_, &ModelSetupPanel::sweepRefusalChanged, sweep,
            [sweep](bool refused) { sweep->setEnabled(!refused); });
    sweep->setEnabled(!setup_->sweepWouldBeRefused());
    run->addAction(tr("&Cancel"), QKeySequence(tr("Ctrl+.")), this, &MainWindow::cancelJob);
    run->addSeparator();
    run->addAction(tr("&Reproduce the paper…"), QKeySequence(tr("Ctrl+Shift+R")), this,
                   [this] {
                       if (const QString folder = reproduce_->chooseFolder(); !folder.isEmpty())
                           reproducePaper(folder);
                   });
    QMenu* exp = menuBar()->addMenu(tr("&Export"));
    exp->addAction(tr("Current &plot (PNG, PDF, SVG)…"), QKeySequence(tr("Ctrl+E")), this, &MainWindow::exportCurrentPlot);
    exp->addAction(tr("&Results table (CSV, Markdown, LaTeX, JSON)…"), QKeySequence(tr("Ctrl+Shift+T")), this, &MainWindow::exportResults);
    exp->addAction(tr("Selected &model (MODEL.json)…"), QKeySequence(tr("Ctrl+Shift+M")), this, &MainWindow::exportModel);
    exp->addAction(tr("&Everything (report folder)…"), QKeySequence(tr("Ctrl+Shift+E")), this, &MainWindow::chooseExportEverything);
    addViewMenu(*this, plots_->tabs());
}

bool MainWindow::openPath(const QString& path) {
    if (path.endsWith(QStringLiteral(".kwworkspace")) || workspace::looksLikeWorkspace(path)) {
        const QString error = openWorkspace(path);
        if (!error.isEmpty())
            showError(error);
        else
            addRecent(path);
        return error.isEmpty();
    }
    const bool ok = session_->openPath(path);
    if (ok)
        addRecent(path);
    return ok;
}

QString MainWindow::saveWorkspace(const QString& path) {
    QString error = workspace::write(
        {session_->state(), setup_->state(), results_->state(), plots_->state()}, path);
    if (error.isEmpty())
        resultsUnsaved_ = false;
    return error;
}

QString MainWindow::openWorkspace(const QString& path) {
    WorkspaceState state;
    if (QString error = workspace::read(path, state); !error.isEmpty())
        return error;
    // In this order: the session gives the setup its shape, the results need the session
    // for their selection, the plots show the restored sweep.
    QString error;
    try {
        if (!state.session.is_null())
            error = session_->setState(state.session);
        if (error.isEmpty() && !state.setup.is_null())
            error = setup_->setState(state.setup);
        if (error.isEmpty() && !state.results.is_null()) {
            error = results_->setState(state.results, currentSource());
            if (error.isEmpty() && results_->lastSweep())
                plots_->showSweep(results_->lastSweep());
        }
        if (error.isEmpty() && !state.plots.is_null())
            error = plots_->setState(state.plots);
    } catch (const nlohmann::json::exception& e) {
        // A part of the right name but the wrong type that no panel's check names.
        error = tr("malformed workspace (%1)").arg(QString::fromStdString(e.what()));
    }
    if (!error.isEmpty())
        return QStringLiteral("%1: %2").arg(path, error);
    resultsUnsaved_ = false;
    showStatus(tr("Workspace %1 open").arg(QFileInfo(path).fileName()));
    log_->info(tr("workspace %1 restored (%2 result rows; restored rows keep no model: fit again "
                  "for traces)")
                   .arg(path)
                   .arg(results_->rowCount()));
    return {};
}

void MainWindow::addRecent(const QString& path) {
    QSettings settings;
    QStringList recent = settings.value(QStringLiteral("recentFiles")).toStringList();
    const QString absolute = QFileInfo(path).absoluteFilePath();
    recent.removeAll(absolute);
    recent.prepend(absolute);
    settings.setValue(QStringLiteral("recentFiles"), recent.mid(0, 10));
    refreshRecent();
}

void MainWindow::refreshRecent() {
    recentMenu_->clear();
    const QStringList recent = QSettings().value(QStringLiteral("recentFiles")).toStringList();
    for (int i = 0; i < recent.size(); ++i) {
        // "&1 /path": a digit as the mnemonic, a '&' in the path shown as itself.
        const QString path = recent[i];
        QString text = QString(path).replace(QLatin1Char('&'), QStringLiteral("&&"));
        if (i < 9)
            text = QStringLiteral("&%1 %2").arg(i + 1).arg(text);
        recentMenu_->addAction(text, this, [this, path] { openPath(path); });
    }
    recentMenu_->setEnabled(!recent.isEmpty());
}

void MainWindow::onSessionChanged() {
    const koopman::Session& s = session_->session();
    setup_->setSession(session_->sharedSession());
    showStatus(tr("Session %1 open").arg(QString::fromStdString(s.name)));
    log_->info(status_->text());
}

ResultSource MainWindow::currentSource() const {
    if (!session_->hasSession())
        return {};
    return {session_->sharedSession(), QString::fromStdString(session_->session().name),
            QFileInfo(session_->sourcePath()).absoluteFilePath()};
}

void MainWindow::onSessionOpened() {
    // Everything that shows one session's data forgets the old one: the selected result,
    // its traces, the sweep figures and the analysis. The result rows stay, each naming its
    // session, and draw on their own session when selected again.
    ++sessionEpoch_;
    plots_->clear();
    analysis_->reset();
    // Except after a recording: the fit the run was watched or controlled with stays
    // selected, and chosen in the Serial panel, for the next run.
    if (reloadingRecordedRun_ && results_->selected())
        results_->redrawSelection();
    else
        results_->view()->clearSelection();
}

bool MainWindow::refuseWhileBusy(const QString& what) {
    if (reproduce_->isBusy()) {
        const QString message =
            tr("The paper's study is running: the %1 was not started. Wait for it, or cancel it (Ctrl+.) first.").arg(what);
        log_->warning(message);
        showStatus(message, true);
        return true;
    }
    if (!runner_->isBusy())
        return false;
    // Starting a job would supersede the running one and drop its work without a word.
    const QString message =
        runner_->isStopping()
            ? tr("The sweep is stopping; start the %1 when its finished cells are in.").arg(what)
            : tr("A %1 is running: the %2 was not started. Wait for it, or cancel it (Ctrl+.) first.")
                  .arg(runner_->busyWith(), what);
    log_->warning(message);
    showStatus(message, true);
    return true;
}

void MainWindow::runFit() {
    if (!session_->hasSession()) {
        showStatus(tr("Open a session first."), true);
        return;
    }
    if (refuseWhileBusy(tr("fit")))
        return;
    jobSource_ = currentSource();
    jobEpoch_ = sessionEpoch_;
    runner_->startFit(session_->sharedSession(), setup_->fitRequest());
}

void MainWindow::runSweep() {
    if (!session_->hasSession()) {
        showStatus(tr("Open a session first."), true);
        return;
    }
    if (refuseWhileBusy(tr("sweep")))
        return;
    jobSource_ = currentSource();
    jobEpoch_ = sessionEpoch_;
    runner_->startSweep(session_->sharedSession(), setup_->sweepRequest());
}

void MainWindow::closeEvent(QCloseEvent* event) {
    QStringList pending;
    if (resultsUnsaved_)
        pending << tr("results not saved in a workspace (%1 rows)").arg(results_->rowCount());
    if (runner_->isBusy())
        pending << tr("a %1 still running").arg(runner_->busyWith());
    if (reproduce_->isBusy())
        pending << tr("the paper's study still running");
#ifdef KW_HAVE_SERIAL
    if (serial_ && serial_->isRecording())
        pending << tr("a recording in progress (it ends incomplete, the rig is sent SAFE)");
#endif
    if (pending.isEmpty()) {
        event->accept();
        return;
    }
    const QString question = tr("Quit Koopman Workbench with %1?").arg(pending.join(tr(", ")));
    QMessageBox::StandardButtons buttons = QMessageBox::Discard | QMessageBox::Cancel;
    if (resultsUnsaved_)
        buttons |= QMessageBox::Save;
    const QMessageBox::StandardButton answer =
        closePrompt_ ? closePrompt_(question, buttons)
                     : QMessageBox::question(this, tr("Quit"), question, buttons, QMessageBox::Cancel);
    if (answer == QMessageBox::Save) {
        const QString path = workspacePathPrompt_
                                 ? workspacePathPrompt_()
                                 : workspace::withSuffix(QFileDialog::getSaveFileName(
                                       this, tr("Save workspace"),
                                       dialogFolders::startPath(dialogFolders::Kind::Workspace,
                                                                QStringLiteral("study.kwworkspace")),
                                       tr("Workspace (*.kwworkspace)")));
        dialogFolders::remember(dialogFolders::Kind::Workspace, path);
        if (path.isEmpty()) {
            event->ignore();
            return;
        }
        if (const QString error = saveWorkspace(path); !error.isEmpty()) {
            showError(error);
            event->ignore();
            return;
        }
        log_->info(tr("workspace saved to %1").arg(path));
    } else if (answer != QMessageBox::Discard) {
        showStatus(tr("Quit cancelled"));
        event->ignore();
        return;
    }
#ifdef KW_HAVE_SERIAL
    if (serial_ && serial_->isRecording())
        serial_->emergencyStop();
#endif
    runner_->cancel();
    reproduce_->cancel();
    event->accept();
}

void MainWindow::cancelJob() {
    runner_->cancel();
    reproduce_->cancel();
}

void MainWindow::reproducePaper(const QString& folder) {
    if (refuseWhileBusy(tr("paper's study")))
        return;
    reproduce_->start(folder);
}

void MainWindow::setReportOpener(std::function<void(const QString&)> open) {
    reproduce_->setReportOpener(std::move(open));
}

ReproducePaperJob* MainWindow::reproducePaperJob() const { return reproduce_->job(); }

void MainWindow::learnMachineRate() {
    // The cache file (or KOOPMAN_FLOPS_RATE) answers at once; otherwise the quarter-second
    // calibration runs on the slot's worker and the estimate switches to it when it is done.
    if (const auto known = knownHostMachineRate()) {
        setup_->setMachineRate(*known);
        return;
    }
    rateJob_.start([this](const JobContext&) -> JobSlot::Delivery {
        const koopman::MachineRate rate = hostMachineRate();
        return [this, rate] { setup_->setMachineRate(rate); };
    });
}

QString MainWindow::exportEverything(const QString& folder) {
    const auto sweep = results_->lastSweep();
    if (!sweep || !session_->hasSession())
        return tr("run a sweep first: \"export everything\" writes the sweep's report");
    try {
        ReportOptions options;
        options.folder = folder.toStdString();
        options.commandLine = QApplication::arguments().join(QLatin1Char(' ')).toStdString();
        const ReportFiles files = writeReport(*sweep, session_->session(), options);
        for (const std::string& w : files.warnings)
            log_->warning(QString::fromStdString(w));
        log_->info(tr("report written to %1 (%2 files)").arg(folder).arg(files.files.size()));
        return {};
    } catch (const std::exception& e) {
        showError(QString::fromStdString(e.what()));
        return QString::fromStdString(e.what());
    }
}

QString MainWindow::saveScreenshots(const QString& folder) { return saveWindowScreenshots(*this, folder); }

void MainWindow::exportCurrentPlot() {
    const QList<QCustomPlot*> plots = plots_->plots();
    QCustomPlot* plot = plots_->tabs()->currentWidget() == analysis_
                            ? analysis_->currentPlot()
                            : plots.value(plots_->tabs()->currentIndex(), plots.first());
    // The resolution chosen last is offered first; "another resolution" asks for one and
    // remembers it (docs/user-guide.md, Exports).
    const int remembered = rememberedPngDpi();
    const QString print = tr("PNG at %1 dpi (*.png)").arg(remembered);
    const QString other = tr("PNG at another resolution… (*.png)");
    const QString screen = tr("PNG at screen resolution (*.png)");
    QString filter = print;
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export plot"), dialogFolders::startPath(dialogFolders::Kind::Export, QStringLiteral("plot.png")),
        QStringList{print, other, screen, tr("PDF (*.pdf)"), tr("SVG (*.svg)")}.join(QStringLiteral(";;")), &filter);
    if (path.isEmpty())
        return;
    dialogFolders::remember(dialogFolders::Kind::Export, path);
    int dpi = filter == screen ? kScreenDpi : remembered;
    if (filter == other) {
        bool ok = false;
        dpi = QInputDialog::getInt(this, tr("Export plot"), tr("Resolution (dots per inch):"), remembered, 36, 1200, 50, &ok);
        if (!ok)
            return;
        rememberPngDpi(dpi);
    }
    const QString error = exportPlot(plot, path, plot->width(), plot->height(), dpi);
    error.isEmpty() ? log_->info(tr("plot written to %1").arg(path)) : showError(error);
}

void MainWindow::exportResults() {
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export results"), dialogFolders::startPath(dialogFolders::Kind::Export, QStringLiteral("results.csv")),
        tr("CSV (*.csv);;Markdown (*.md);;LaTeX (*.tex);;JSON (*.json)"));
    if (path.isEmpty())
        return;
    dialogFolders::remember(dialogFolders::Kind::Export, path);
    const QString error = exportResultsTable(*results_->shownModel(), path); // in the order shown
    error.isEmpty() ? log_->info(tr("results written to %1").arg(path)) : showError(error);
}

void MainWindow::exportModel() {
    const ResultEntry* e = results_->selected();
    if (!e || !e->outcome->model || !session_->hasSession()) {
        showStatus(tr("Select a fitted model in the Results table first."), true);
        return;
    }
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Save model"), dialogFolders::startPath(dialogFolders::Kind::Export, QStringLiteral("model.json")),
        tr("Model (*.json)"));
    if (path.isEmpty())
        return;
    dialogFolders::remember(dialogFolders::Kind::Export, path);
    try {
        const nlohmann::json model = koopman::savedModelJson(*e->outcome, session_->session());
        koopman::writeFileAtomically(path.toStdString(), model.dump(2) + "\n");
        log_->info(tr("model written to %1").arg(path));
    } catch (const std::exception& ex) {
        showError(QString::fromStdString(ex.what()));
    }
}

void MainWindow::chooseExportEverything() {
    const QString folder = QFileDialog::getExistingDirectory(this, tr("Export everything into"),
                                                             dialogFolders::startPath(dialogFolders::Kind::Export));
    if (!folder.isEmpty()) {
        dialogFolders::remember(dialogFolders::Kind::Export, folder, true);
        const QString error = exportEverything(folder);
        showStatus(error.isEmpty() ? tr("Report written to %1").arg(folder) : error, !error.isEmpty());
    }
}

void MainWindow::saveWorkspaceAs() {
    const QString path = workspace::withSuffix(QFileDialog::getSaveFileName(
        this, tr("Save workspace"), dialogFolders::startPath(dialogFolders::Kind::Workspace, QStringLiteral("study.kwworkspace")),
        tr("Workspace (*.kwworkspace)")));
    if (path.isEmpty())
        return;
    dialogFolders::remember(dialogFolders::Kind::Workspace, path);
    const QString error = saveWorkspace(path);
    if (!error.isEmpty())
        return showError(error);
    addRecent(path);
    log_->info(tr("workspace saved to %1").arg(path));
}

void MainWindow::chooseWorkspace() {
    // Whatever file is chosen is read as a workspace: a session picked here by mistake is
    // reported as "not a Koopman workspace", not as a bad session.
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Open workspace"), {}, tr("Workspace (*.kwworkspace);;All files (*)"));
    if (path.isEmpty())
        return;
    const QString error = openWorkspace(path);
    error.isEmpty() ? addRecent(path) : showError(error);
}

} // namespace kw
