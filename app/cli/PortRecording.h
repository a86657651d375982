#pragma once
/// @file PortRecording.h
/// @brief One run of the recorder on a serial port, from the command line: `record` (the
/// excitation) and `control --port` (Koopman MPC) both drive it this way.
#include "serial/Recorder.h"

#include <QString>

namespace kwcli {

/// Runs `plan` on the rig at `port` on a thread of its own (kw::serial::RecorderThread) and
/// waits for the end, relaying the rig's identity, stalls and `E` lines to stderr as
/// "<command>: …". Ctrl-C / SIGTERM abort the run (SAFE, the run kept as far as it went). The
/// thread is joined before this returns, so the plan's input policy is the caller's to read.
[[nodiscard]] kw::serial::RecordingOutcome recordOnPort(const kw::serial::RecordingPlan& plan,
                                                        const QString& port, int baud,
                                                        const QString& command);

} // namespace kwcli
