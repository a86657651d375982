#pragma once
#include "gui/panels/ResultsPanel.h"
#include "jobs/JobSlot.h"
#include "koopman/analysis/ModelAnalysis.h"

#include <QWidget>

#include <memory>
#include <optional>

class QCustomPlot;
class QLabel;
class QTabWidget;
class QTableWidget;

namespace kw {

/// @brief The Analysis tab (docs/analysis.md): for the model selected in the Results table,
/// its eigenvalues against the unit circle with the mode table, the Bode magnitude and phase
/// of each input–output pair (linear models), the error-versus-horizon curve and the residual
/// correlations with their 99 % band on the session's test parts.
///
/// The analysis runs on a JobSlot off the GUI thread, and only while the tab is shown: a
/// selection made while it is hidden is analysed when it is next shown.
class AnalysisPanel : public QWidget {
    Q_OBJECT
public:
    explicit AnalysisPanel(QWidget* parent = nullptr);

    /// Analyses `entry`'s model on `session` (now if the tab is visible, else when shown).
    void showEntry(const ResultEntry& entry, std::shared_ptr<const koopman::Session> session);

    /// Forgets the model shown (another session was opened); a running analysis is dropped.
    void reset();

    /// The analysis drawn last (null before any).
    [[nodiscard]] const koopman::ModelAnalysis* current() const {
        return current_ ? &*current_ : nullptr;
    }
    /// The fit whose model is analysed (or waits to be, the tab hidden); null when none.
    [[nodiscard]] const koopman::FitOutcome* subject() const { return outcome_.get(); }
    [[nodiscard]] bool pending() const { return job_.isBusy() || dirty_; }
    [[nodiscard]] int shownCount() const { return shown_; }
    [[nodiscard]] QList<QCustomPlot*> plots() const;
    /// The plot of the sub-tab in front (for Export → Current plot).
    [[nodiscard]] QCustomPlot* currentPlot() const;
    [[nodiscard]] QTabWidget* tabs() const { return tabs_; }
    [[nodiscard]] QTableWidget* modeTable() const { return modes_; }

signals:
    void analysisShown();
    void errorOccurred(const QString& message);

protected:
    void showEvent(QShowEvent* event) override;

private:
    void start();
    void draw();
    void clear(const QString& message);

    QLabel* summary_;
    QTabWidget* tabs_;
    QCustomPlot* poles_;
    QTableWidget* modes_;
    QCustomPlot* bode_;
    QCustomPlot* horizon_;
    QCustomPlot* residuals_;
    std::shared_ptr<const koopman::FitOutcome> outcome_;
    std::shared_ptr<const koopman::Session> session_;
    QString title_;
    std::optional<koopman::ModelAnalysis> current_;
    JobSlot job_;
    bool dirty_ = false;
    int shown_ = 0;
};

} // namespace kw
