#include "cli/PortRecording.h"

#include "cli/CliSupport.h"
#include "serial/RecorderThread.h"
#include "serial/SerialPortTransport.h"
#include "serial/TerminationSignals.h"

#include <QEventLoop>

namespace kwcli {

kw::serial::RecordingOutcome recordOnPort(const kw::serial::RecordingPlan& plan,
                                          const QString& port, int baud, const QString& command) {
    // The recording lives on its own thread (with the serial port it is given); this one only
    // waits and relays messages. `recording` owns both and joins the thread on every way out.
    kw::serial::RecorderThread recording(command);
    kw::serial::Recorder* recorder =
        recording.launch(plan, std::make_unique<kw::serial::SerialPortTransport>(port, baud));
    const QString prefix = QStringLiteral("koopman-cli ") + command + QStringLiteral(": ");
    QEventLoop loop;
    QObject::connect(recorder, &kw::serial::Recorder::finished, &loop, &QEventLoop::quit,
                     Qt::QueuedConnection);
    QObject::connect(recorder, &kw::serial::Recorder::identified, &loop,
                     [prefix](const QString& rig) { printError(prefix + "rig ready: " + rig); });
    QObject::connect(recorder, &kw::serial::Recorder::stalled, &loop, [prefix](double silent) {
        printError(prefix + QStringLiteral("stall: no sample for %1 s").arg(silent, 0, 'f', 2));
    });
    QObject::connect(recorder, &kw::serial::Recorder::rigReported, &loop,
                     [prefix](int code, const QString& text) {
                         printError(prefix + QStringLiteral("rig says E %1 %2").arg(code).arg(text));
                     });
    kw::serial::TerminationSignals termination;
    QObject::connect(&termination, &kw::serial::TerminationSignals::requested, recorder,
                     [recorder](int number) {
                         recorder->abort(kw::serial::TerminationSignals::describe(number));
                     });
    QMetaObject::invokeMethod(recorder, &kw::serial::Recorder::start, Qt::QueuedConnection);
    loop.exec();
    const kw::serial::RecordingOutcome outcome = recorder->outcome();
    recording.release();
    return outcome;
}

} // namespace kwcli
