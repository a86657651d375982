#pragma once
/// @file ControlTab.h
/// @brief The Serial panel's Control page (issue 14 item 4): Koopman MPC on the connected rig.
/// The user picks a model (the fit selected in Results or a MODEL.json: the ModelChooser), a
/// reference (generated inside the training range, or a REF.csv), the horizon N_p, the
/// weights q, r, s, optional output bounds, the settle time, the duration, the session and
/// the run; everything is checked against the rig before Start is offered, the reason shown
/// otherwise. Start hands the panel a RecordingPlan whose inputs come from an MpcInputPolicy:
/// the panel's recorder runs it (SAFE, watchdog, emergency stop, the store) as it runs an
/// excitation. While it runs, ControlPlot shows the reference, the measured outputs and the
/// last plan's prediction (rolled out on the recorder's thread); at the end, the tracking
/// NRMSE, the solve times and the late solves.
#include "koopman/control/ClosedLoop.h"
#include "koopman/control/Reference.h"
#include "koopman/evaluation/SavedModel.h"
#include "koopman/protocol/RigDescription.h"
#include "serial/Recorder.h"

#include <QString>
#include <QStringList>
#include <QWidget>

#include <functional>
#include <memory>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QScrollArea;

namespace kw::serial {
class MpcInputPolicy;
}

namespace kw {

class ControlPlot;
class ElidedLabel;
class ModelChooser;

class ControlTab : public QWidget {
    Q_OBJECT
public:
    explicit ControlTab(QWidget* parent = nullptr);
    ~ControlTab() override;

    /// The plugins a MODEL.json is rebuilt with.
    void setPlugins(koopman::PluginLookup plugins);
    /// Offers the fit selected in Results (`make` null: none), as the overlay's chooser does.
    void offerFitted(const QString& label, std::function<koopman::SavedModel()> make);
    /// The open session: control runs go there when it is a control session of the rig,
    /// otherwise into `<rig>-control` beside it (made from the rig on the first run).
    void setSessionFolder(const QString& folder);
    /// The identified rig, the path it is connected on, and the recorder whose samples and
    /// run ends this tab reads (only for the runs it started).
    void setRig(const koopman::protocol::RigDescription& rig, const QString& path,
                kw::serial::Recorder* recorder);
    /// The panel's state: whether a run may start now, and whether one is being recorded.
    void setPanelState(bool canStart, bool recording);

    /// Chooses a REF.csv as the reference (what the file dialog does).
    void chooseReferenceFile(const QString& path);
    /// Why Start is not offered (empty: it is, or no rig is connected).
    [[nodiscard]] QString problem() const { return problem_; }
    /// The reference the next run (or the one running) follows, in the outputs' units.
    [[nodiscard]] const koopman::Reference& reference() const { return reference_; }

protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

signals:
    /// Start was pressed and everything fits: the panel records `plan`.
    void startRequested(const kw::serial::RecordingPlan& plan);
    /// Stop was pressed: the run ends as the recorder's stop ends it (kept, complete).
    void stopRequested();
    /// One line for the log.
    void message(const QString& line);

private:
    void buildUi();
    void loadModel(const QString& path);
    void browseReference();
    /// Checks model, rig, weights, bounds, reference, folder and run name; says the first
    /// that does not fit, proposes a free run name, enables Start.
    void check();
    void start();
    void onSample(double t, const QVector<double>& outputs);
    void onRunFinished(const kw::serial::RecordingOutcome& outcome);
    void showProblem(const QString& text);
    [[nodiscard]] koopman::ControlWeights weights() const;  ///< throws naming a field
    [[nodiscard]] koopman::Reference makeReference() const; ///< throws naming the file
    [[nodiscard]] double samplePeriod() const;
    [[nodiscard]] double runSeconds() const;
    [[nodiscard]] koopman::RecordingSource controlSource() const;
    [[nodiscard]] QString proposeFolder(const QString& open) const;

    ModelChooser* chooser_ = nullptr; ///< model and N_p
    QComboBox* referenceBox_ = nullptr;
    QPushButton* openReference_ = nullptr;
    QDoubleSpinBox* q_ = nullptr;
    QDoubleSpinBox* r_ = nullptr;
    QDoubleSpinBox* s_ = nullptr;
    QDoubleSpinBox* settle_ = nullptr;
    QDoubleSpinBox* duration_ = nullptr;
    QLineEdit* yMin_ = nullptr;
    QLineEdit* yMax_ = nullptr;
    QLineEdit* session_ = nullptr;
    QLineEdit* run_ = nullptr;
    QPushButton* start_ = nullptr;
    QPushButton* stop_ = nullptr;
    QPushButton* setupToggle_ = nullptr; ///< after a run: the setup or the run's plot
    ElidedLabel* problemLabel_ = nullptr; ///< why Start is not offered, or what it will do
    ElidedLabel* result_ = nullptr;       ///< the last run's tracking NRMSE and solve times
    ControlPlot* plot_ = nullptr;
    QScrollArea* setupArea_ = nullptr;

    koopman::PluginLookup plugins_;
    bool havePlugins_ = false;
    std::function<koopman::SavedModel()> fitted_;
    QString fittedLabel_;
    std::shared_ptr<const koopman::SavedModel> model_;
    QString modelProblem_; ///< why the chosen model can not be loaded or controlled with
    koopman::Reference reference_;
    koopman::protocol::RigDescription rig_;
    bool haveRig_ = false;
    QString rigPath_;
    QString openSession_;
    QStringList sessionRuns_;
    QString problem_;
    bool canStart_ = false;
    bool panelRecording_ = false;
    bool mine_ = false;  ///< the run being recorded is this tab's
    int generation_ = 0; ///< predictions of an earlier run are dropped
    std::shared_ptr<kw::serial::MpcInputPolicy> policy_;
};

} // namespace kw
