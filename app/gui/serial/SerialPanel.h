#pragma once
/// @file SerialPanel.h
/// @brief The live serial panel: connect to a rig, set up the excitation (with a preview),
/// record a run into a session, watch inputs, pressures and outputs live, stop it — and an
/// emergency stop (Esc) that sends SAFE whatever is going on.
///
/// The panel only displays and commands. The recording (kw::serial::Recorder with the serial
/// port transport the panel builds for it) lives on a thread of its own, owned by the panel's
/// RecorderThread; the panel talks to it with queued calls and hears back through its signals.
#include "serial/Recorder.h"
#include "serial/RecorderThread.h"

#include <QElapsedTimer>
#include <QTimer>
#include <QWidget>

class QComboBox;
class QCustomPlot;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace kw {

/// @brief A QWidget the main window docks ("Serial").
class SerialPanel : public QWidget {
    Q_OBJECT
public:
    explicit SerialPanel(QWidget* parent = nullptr);
    ~SerialPanel() override;

    /// The session folder new runs go to (the main window passes the open session's folder).
    void setSessionFolder(const QString& folder);
    /// The excitation the current settings give over the planned duration, one row a sample.
    [[nodiscard]] koopman::Matrix previewExcitation() const;
    /// True while a run is being recorded (quitting asks first).
    [[nodiscard]] bool isRecording() const { return recording_; }

public slots:
    void refreshPorts();
    /// Sends SAFE now (and ends a run in progress, incomplete).
    void emergencyStop();

signals:
    /// A run was recorded (complete or not) into `sessionFolder`: the session should reload.
    void runRecorded(const QString& sessionFolder, const QString& run, bool complete);
    /// One line for the log panel.
    void message(const QString& line);

private:
    void buildUi();
    void toggleConnection();
    void startRecording();
    void stopRecording();
    void makeRecorder();
    void dropRecorder();
    void onIdentified(const QString& rigLine);
    void onSample(qulonglong row, double t, const QVector<double>& duties,
                  const QVector<double>& pressures, const QVector<double>& outputs);
    void onProgress(qulonglong received, qulonglong dropped, qulonglong duplicates,
                    qulonglong malformed, qulonglong planned);
    void onFinished(bool complete, const QString& reason);
    void updatePreview();
    void updateButtons();
    void replotLive();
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
    QCustomPlot* preview_ = nullptr;
    QPushButton* start_ = nullptr;
    QPushButton* stop_ = nullptr;
    QPushButton* emergency_ = nullptr;
    QCustomPlot* inputsPlot_ = nullptr;
    QCustomPlot* pressuresPlot_ = nullptr;
    QCustomPlot* outputsPlot_ = nullptr;
    QLabel* counters_ = nullptr;
    QLabel* status_ = nullptr;

    kw::serial::RecorderThread recorderThread_{QStringLiteral("serial-recorder")};
    kw::serial::Recorder* recorder_ = nullptr; ///< recorderThread_'s, lives on its thread
    bool ready_ = false;
    bool recording_ = false;
    int inputs_ = 1; ///< channels of the identified rig (preview before: 1)
    double samplePeriod_ = 0.1;
    QElapsedTimer elapsed_;
    QTimer replotTimer_;
    qulonglong planned_ = 0;
};

} // namespace kw
