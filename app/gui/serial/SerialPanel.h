#pragma once
/// @file SerialPanel.h
/// @brief The live serial panel: connect to a rig (a USB port, a virtual rig's pty, or a
/// virtual rig started right here), set up the excitation (its preview drawn under the live
/// duties), record runs into a session one after another on the same connection, watch
/// inputs, pressures and outputs live, stop — and an emergency stop (Esc) that sends SAFE
/// whatever is going on and says whether the rig acknowledged it.
///
/// The panel only displays and commands. The recording (kw::serial::Recorder, keepLink: it
/// stays connected between runs) lives on a thread of its own, owned by the panel's
/// RecorderThread; the panel talks to it with queued calls and hears back through its signals.
/// Start is offered only when the run can be recorded: the session's channels and sample
/// period are the rig's and the run name is free — otherwise the reason is shown and nothing
/// is sent to the rig.
#include "koopman/evaluation/FitRunner.h"
#include "koopman/evaluation/SavedModel.h"
#include "koopman/protocol/RigDescription.h"
#include "serial/Recorder.h"
#include "serial/RecorderThread.h"

#include <QElapsedTimer>
#include <QStringList>
#include <QTimer>
#include <QWidget>

#include <functional>
#include <memory>

class QComboBox;
class QCPGraph;
class QCustomPlot;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTabWidget;

namespace kw::serial {
class VirtualRigThread;
}

namespace kw {

class ControlTab;
class ModelChooser;
class ElidedLabel;
class LiveRunPlots;
class ModelOverlay;

/// @brief A QWidget the main window docks ("Serial").
class SerialPanel : public QWidget {
    Q_OBJECT
public:
    explicit SerialPanel(QWidget* parent = nullptr);
    ~SerialPanel() override;

    /// The dock's scroll area sizes a panel holding word-wrapped labels by heightForWidth,
    /// which QLayout answers from preferred heights (every page's, the Control page's
    /// 321 px among them): at 1366x768 the panel grew to 496 px in a 412 px dock as soon as
    /// the status line had text, and the live plots scrolled off. Its minimum is all it
    /// needs; the pages share what the dock has beyond it.
    [[nodiscard]] int heightForWidth(int width) const override;

    /// The session folder new runs go to (the main window passes the open session's folder).
    void setSessionFolder(const QString& folder);
    /// The plugins a saved model chosen for the live overlay is rebuilt with.
    void setModelPlugins(koopman::PluginLookup plugins);
    /// Offers the fit selected in the main window to the overlay (`make` null: none).
    void offerFittedModel(const QString& label, std::function<koopman::SavedModel()> make);
    /// The excitation the current settings give over the planned duration, one row a sample.
    [[nodiscard]] koopman::Matrix previewExcitation() const;
    /// True while a run is being recorded (quitting asks first).
    [[nodiscard]] bool isRecording() const { return recording_; }
    /// True while a rig is connected (between its identification and the link's end).
    [[nodiscard]] bool isConnected() const { return identified_; }
    /// Why Start is not offered now (empty when it is, or when no rig is connected yet).
    [[nodiscard]] QString startBlocker() const { return blocker_; }

public slots:
    void refreshPorts();
    /// Sends SAFE now (and ends a run in progress, incomplete), and says so in red.
    void emergencyStop();

signals:
    /// A run was recorded (complete or not) into `sessionFolder`: the session should reload.
    void runRecorded(const QString& sessionFolder, const QString& run, bool complete);
    /// The link to a rig came up (identified) or went down.
    void connectionChanged(bool connected);
    /// One line for the log panel.
    void message(const QString& line);

private:
    void buildUi(); ///< SerialPanelLayout.cpp, with the two pages below
    QWidget* buildRigPage(QWidget* parent);
    /// The Excitation page; `chooser` receives its ModelChooser (the model over the outputs).
    QWidget* buildExcitationPage(QWidget* parent, ModelChooser** chooser);
    void toggleConnection();
    void connectTo(const QString& path);
    /// Records `plan`: an excitation (the Excitation page's) or a control run (ControlTab's).
    void startRecording(const kw::serial::RecordingPlan& plan);
    void stopRecording();
    void dropRecorder();
    void onIdentified();
    void onReady();
    void onSample(qulonglong row, double t, const QVector<double>& duties,
                  const QVector<double>& pressures, const QVector<double>& outputs);
    void onProgress(qulonglong received, qulonglong dropped, qulonglong duplicates,
                    qulonglong malformed, qulonglong planned);
    void onRunFinished(const kw::serial::RecordingOutcome& outcome);
    void onSafeReported(bool acknowledged);
    void onLinkClosed(const QString& reason);
    /// Re-reads the session (its runs, whether it fits the rig), proposes a free run name and
    /// decides whether Start is offered.
    void checkTarget();
    /// Points the session field at a new folder beside the open one, named after the rig.
    void useNewSessionFolder();
    void showStatus(const QString& text, bool alarm = false);
    void updatePreview();
    void updateButtons();
    void replotLive();
    [[nodiscard]] QString portPath() const;
    [[nodiscard]] kw::serial::RecordingPlan currentPlan() const;

    QComboBox* port_ = nullptr;
    QComboBox* baud_ = nullptr;
    QPushButton* refresh_ = nullptr;
    QPushButton* connect_ = nullptr;
    QLabel* identity_ = nullptr;
    QLineEdit* session_ = nullptr;
    QLineEdit* run_ = nullptr;
    QDoubleSpinBox* duration_ = nullptr;
    QDoubleSpinBox* transition_ = nullptr;
    QDoubleSpinBox* lo_ = nullptr;
    QDoubleSpinBox* hi_ = nullptr;
    QSpinBox* seed_ = nullptr;
    QComboBox* role_ = nullptr;
    QPushButton* start_ = nullptr;
    QPushButton* stop_ = nullptr;
    QPushButton* emergency_ = nullptr;
    QTabWidget* pages_ = nullptr;       ///< Rig, Excitation, Control, Live
    QCustomPlot* preview_ = nullptr;    ///< the planned excitation (Excitation page)
    LiveRunPlots* live_ = nullptr;      ///< the Live page's plots
    ModelOverlay* overlay_ = nullptr;   ///< the model drawn over the live outputs
    ControlTab* control_ = nullptr;     ///< the Control page: MPC runs on the rig
    QPushButton* newSession_ = nullptr; ///< offered when the session is not the rig's
    ElidedLabel* blockerLabel_ = nullptr;
    ElidedLabel* counters_ = nullptr;
    QLabel* status_ = nullptr;

    kw::serial::RecorderThread recorderThread_{QStringLiteral("serial-recorder")};
    kw::serial::Recorder* recorder_ = nullptr; ///< recorderThread_'s, lives on its thread
    std::unique_ptr<kw::serial::VirtualRigThread> virtualRig_; ///< a rig started here
    koopman::protocol::RigDescription rig_; ///< the connected rig's table (a copy)
    bool identified_ = false;
    bool ready_ = false;
    bool recording_ = false;
    bool userDisconnect_ = false;
    QString connectedPath_;
    kw::serial::RecordingPlan running_; ///< the run being recorded, or the last one
    QString blocker_;
    QStringList sessionRuns_; ///< runs of the session folder, as last read
    int inputs_ = 1;          ///< channels of the identified rig (preview before: 1)
    double samplePeriod_ = 0.1;
    QElapsedTimer elapsed_;
    QTimer replotTimer_;
};

} // namespace kw
