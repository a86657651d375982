# koopman_serial: serial acquisition (shared/PROTOCOL.md). The Recorder (handshake, excitation,
# the run through core's RecordingStore) over an injected ByteTransport — SerialPortTransport
# (QSerialPort, also for ptys) or ReplayTransport (a recorded byte stream) — on the thread a
# RecorderThread owns; and the virtual rig served on a pseudo-terminal (PseudoTerminal,
# VirtualRigEndpoint, VirtualRigServer).
kw_app_library(koopman_serial . LIBS koopman_core Qt6::Core Qt6::SerialPort)
# openpty() lives in libutil on glibc.
target_link_libraries(koopman_serial PRIVATE util)
