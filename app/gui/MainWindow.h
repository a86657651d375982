#pragma once
#include "gui/panels/ResultsPanel.h"
#include "jobs/JobSlot.h"

#include <QMainWindow>
#include <QMessageBox>

#include <functional>

class QLabel;
class QMenu;
class QProgressBar;
class QPushButton;

namespace kw {

class AnalysisPanel;
class JobRunner;
class LogPanel;
class ModelSetupPanel;
class PlotsPanel;
class PluginRegistry;
class ReproducePaperAction;
class ReproducePaperJob;
class SerialPanel;
class SessionPanel;
class SweepFeedback;

/// @brief The workbench window: composition only. It owns the panels as docks, the menus
/// and shortcuts, and wires the panels to the job runner through signals.
class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(PluginRegistry& registry, QWidget* parent = nullptr);
    ~MainWindow() override;

    [[nodiscard]] SessionPanel* sessionPanel() const { return session_; }
    [[nodiscard]] ModelSetupPanel* modelSetupPanel() const { return setup_; }
    [[nodiscard]] ResultsPanel* resultsPanel() const { return results_; }
    [[nodiscard]] PlotsPanel* plotsPanel() const { return plots_; }
    [[nodiscard]] AnalysisPanel* analysisPanel() const { return analysis_; }
    [[nodiscard]] LogPanel* logPanel() const { return log_; }
    [[nodiscard]] JobRunner* jobRunner() const { return runner_; }
    [[nodiscard]] const PluginRegistry& registry() const { return registry_; }
    /// The status bar's message (errors are shown there and in the Log panel).
    [[nodiscard]] QString statusText() const;
    /// The progress bar: a sweep's share of the estimated work done, in kProgressSteps (a
    /// cancelled sweep shows the share of cells it finished).
    [[nodiscard]] QProgressBar* progressBar() const { return progress_; }
    static constexpr int kProgressSteps = 1000;
    /// The running sweep's progress line (the status bar shows its text).
    [[nodiscard]] SweepFeedback* sweepFeedback() const { return sweepFeedback_; }
    /// True when the Results table holds rows not saved in a workspace since they came.
    [[nodiscard]] bool hasUnsavedResults() const { return resultsUnsaved_; }

    /// Asks whether to quit with unsaved work: gets the question and the buttons offered
    /// (Save only when there are unsaved results), returns the one chosen.
    using ClosePrompt =
        std::function<QMessageBox::StandardButton(const QString& question, QMessageBox::StandardButtons buttons)>;
    /// Replaces the quit question's message box (tests answer it; null: the message box).
    void setClosePrompt(ClosePrompt prompt) { closePrompt_ = std::move(prompt); }
    /// Replaces what opens the finished paper report (tests; null: QDesktopServices opens
    /// the report folder).
    void setReportOpener(std::function<void(const QString& indexFile)> open);
    [[nodiscard]] ReproducePaperJob* reproducePaperJob() const;
    /// Replaces the "Save workspace" file dialog the quit question's Save opens (tests).
    void setWorkspacePathPrompt(std::function<QString()> prompt) { workspacePathPrompt_ = std::move(prompt); }

public slots:
    bool openPath(const QString& path);
    void runFit();
    void runSweep();
    void cancelJob();
    /// Run → Reproduce the paper: the virtual arms simulated and swept into `folder`, the
    /// report written to `folder`/report and opened (ReproducePaperJob).
    void reproducePaper(const QString& folder);
    /// Writes the same report folder as `koopman-cli sweep --report`; returns "" or an error.
    QString exportEverything(const QString& folder);
    /// Saves a PNG of each panel into `folder` (for docs/user-guide.md); returns "" or an error.
    QString saveScreenshots(const QString& folder);
    /// Writes every panel's state into a workspace file; returns "" or a message naming the file.
    QString saveWorkspace(const QString& path);
    /// Restores a workspace (session, roles and splits, setup, sweep grid, results, plot
    /// selection) without refitting; returns "" or a message naming the file and the field.
    QString openWorkspace(const QString& path);

signals:
    void jobFinished();

protected:
    /// Quit (Ctrl+Q) and closing the window ask first when results are unsaved, a fit or
    /// sweep is running, or a recording is in progress.
    void closeEvent(QCloseEvent* event) override;

private:
    /// The open session as a result's source (its name and path).
    [[nodiscard]] ResultSource currentSource() const;
    /// A running job is never silently replaced: says so and returns true when busy.
    bool refuseWhileBusy(const QString& what);
    void onSessionOpened();
    void createMenus();
    void showStatus(const QString& text, bool isError = false);
    void showError(const QString& message);
    void addRecent(const QString& path);
    void refreshRecent();
    void onSessionChanged();
    void exportCurrentPlot();
    void exportResults();
    void exportModel();
    void chooseExportEverything();
    void saveWorkspaceAs();
    void chooseWorkspace();
    void learnMachineRate();

    PluginRegistry& registry_;
    SessionPanel* session_;
    ModelSetupPanel* setup_;
    ResultsPanel* results_;
    PlotsPanel* plots_;
    AnalysisPanel* analysis_;
    LogPanel* log_;
    JobRunner* runner_;
    QProgressBar* progress_;
    QPushButton* cancel_;
    QLabel* status_; ///< one elided line: a long message never widens the window
    SweepFeedback* sweepFeedback_;
    QMenu* recentMenu_ = nullptr;
    SerialPanel* serial_ = nullptr;
    ResultSource jobSource_;   ///< the session the running job works on
    quint64 sessionEpoch_ = 0; ///< counts the sessions opened
    bool reloadingRecordedRun_ = false; ///< the session opening is the one a run was recorded into
    quint64 jobEpoch_ = 0;     ///< sessionEpoch_ when the running job started
    int sweepTotal_ = 0;       ///< the running sweep's cell count, once its progress says
    bool jobCancelled_ = false;
    bool resultsUnsaved_ = false;
    ClosePrompt closePrompt_;
    std::function<QString()> workspacePathPrompt_;
    ReproducePaperAction* reproduce_;
    JobSlot rateJob_; ///< measures the host's fit rate once, off the GUI thread
};

} // namespace kw
