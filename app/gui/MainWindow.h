#pragma once
#include "jobs/JobSlot.h"

#include <QMainWindow>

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
class ResultsPanel;
class SessionPanel;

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

public slots:
    bool openPath(const QString& path);
    void runFit();
    void runSweep();
    void cancelJob();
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

private:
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
    QLabel* status_;
    QMenu* recentMenu_ = nullptr;
    JobSlot rateJob_; ///< measures the host's fit rate once, off the GUI thread
};

} // namespace kw
