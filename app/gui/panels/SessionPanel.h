#pragma once
#include "koopman/data/Session.h"
#include "koopman/data/SessionIo.h"

#include <QWidget>

#include <memory>

class QComboBox;
class QCustomPlot;
class QLabel;
class QSpinBox;
class QTableWidget;

namespace kw {

/// @brief The Session dock: the runs of the open session (role, length, channels), imports
/// (session folder, CSV with a column mapping, .mat), role and split editing, and a plot of
/// the selected run's raw inputs and outputs.
class SessionPanel : public QWidget {
    Q_OBJECT
public:
    explicit SessionPanel(QWidget* parent = nullptr);

    /// The raw plot's least height: a title, a legend row and two panels of readable ticks
    /// (the dock scrolls on a short screen rather than squash them).
    static constexpr int kRawPlotMinimumHeight = 360;
    /// Ticks per axis of the raw plot: few enough that a narrow dock's labels never overlap.
    static constexpr int kRawPlotTicks = 4;
    /// The raw data of the run shown: inputs above, outputs below.
    [[nodiscard]] QCustomPlot* rawPlot() const { return plot_; }

    [[nodiscard]] bool hasSession() const { return bool(session_); }
    [[nodiscard]] const koopman::Session& session() const { return *session_; }
    /// The open session, shared immutably with jobs and plots (null before any): an edit of
    /// a run's role or split makes a new session, so what a running job sees never changes.
    [[nodiscard]] std::shared_ptr<const koopman::Session> sharedSession() const { return session_; }
    /// Where the session came from (a folder, session.json, .csv or .mat).
    [[nodiscard]] QString sourcePath() const { return source_; }

    /// The open session as a workspace saves it: {"path": absolute source or null,
    /// "csv_columns": {"inputs", "outputs"} for a CSV, "runs": [{"name", "role", "split"}],
    /// "shown_run": the run selected in the table}
    /// — every run's role and split as edited here.
    [[nodiscard]] nlohmann::json state() const;
    /// Opens the state's session and applies its roles and splits; returns "" or a message
    /// naming the field ("session.runs[1].split: …").
    [[nodiscard]] QString setState(const nlohmann::json& state);

public slots:
    /// Opens any session path (CSV asks for its columns unless `csv` is given). Returns
    /// false and emits errorOccurred on bad input.
    bool openPath(const QString& path, const koopman::CsvColumns& csv = {});
    void setSession(koopman::Session session, const QString& source);
    void chooseFolder();
    void chooseCsv();
    void chooseMat();

    /// The run shown in the Role/Split editor and the raw plot (-1: none).
    [[nodiscard]] int shownRun() const { return shownRun_; }

signals:
    /// The runs table's columns changed width: a scroll area around the panel follows.
    void minimumWidthChanged();
    /// The session changed: another one was opened, or a run's role or split was edited.
    void sessionChanged();
    /// Another session was opened (emitted before sessionChanged): per-session state
    /// elsewhere (selections, traces, analysis) must be reset.
    void sessionOpened();
    void errorOccurred(const QString& message);
    void warningIssued(const QString& message);

private:
    [[nodiscard]] QString lastDirectory() const;
    void rememberDirectory(const QString& dir);
    void fitColumns();
    void refreshTable();
    void showRun(int row);
    void applyRoleEdit();

    std::shared_ptr<const koopman::Session> session_;
    QString source_;
    koopman::CsvColumns csv_; ///< the columns a CSV session was read with
    QLabel* summary_;
    QTableWidget* runs_;
    QComboBox* role_;
    QSpinBox* split_;
    QCustomPlot* plot_;
    int shownRun_ = -1;
};

} // namespace kw
