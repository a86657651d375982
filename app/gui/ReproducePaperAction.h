#pragma once
#include <QObject>
#include <QString>

#include <functional>

class QProgressBar;
class QPushButton;
class QWidget;

namespace kw {

class LogPanel;
class PluginRegistry;
class ReproducePaperJob;

/// @brief Run → Reproduce the paper, as the window shows it: the folder dialog, the
/// ReproducePaperJob it owns, its progress on the window's progress bar and status line, the
/// Cancel button, and the finished report opened. The window keeps only the menu entry and
/// the refusal while another job runs.
class ReproducePaperAction : public QObject {
    Q_OBJECT
public:
    /// Where the action reports: the window's progress bar (`progressSteps` for done), its
    /// Cancel button, the log, and the status line (`showStatus(text, isError)`).
    struct Feedback {
        QProgressBar* progress = nullptr;
        int progressSteps = 1000;
        QPushButton* cancel = nullptr;
        LogPanel* log = nullptr;
        std::function<void(const QString& text, bool isError)> showStatus;
    };
    ReproducePaperAction(const PluginRegistry& registry, Feedback feedback, QWidget* parent);

    /// The folder dialog (remembered as the export folder); "" when cancelled.
    [[nodiscard]] QString chooseFolder();
    /// Starts the study into `folder` (ReproducePaperRequest::paper).
    void start(const QString& folder);
    void cancel();
    [[nodiscard]] bool isBusy() const;
    [[nodiscard]] ReproducePaperJob* job() const { return job_; }
    /// Replaces what opens the finished report (tests; null: QDesktopServices opens the
    /// report folder).
    void setReportOpener(std::function<void(const QString& indexFile)> open) {
        openReport_ = std::move(open);
    }

signals:
    /// The study finished, failed or was cancelled.
    void ended();

private:
    void showError(const QString& message);

    QWidget* parent_;
    ReproducePaperJob* job_;
    Feedback feedback_;
    std::function<void(const QString&)> openReport_;
};

} // namespace kw
