#pragma once
/// @file SerialPortTransport.h
/// @brief The byte transport over one QSerialPort: a USB serial port or a pseudo-terminal's
/// slave path (koopman-cli rig --pty), both opened alike.
#include "serial/ByteTransport.h"

#include <QSerialPort>

namespace kw::serial {

/// @brief Opens, reads, writes and closes one serial port.
///
/// On the first error other than NoError and TimeoutError the port is closed and `failed` is
/// emitted once: a pulled cable (a pty whose master closed) otherwise repeats its error without
/// end while the port stays open (shared/PROTOCOL.md, measured notes).
class SerialPortTransport : public ByteTransport {
    Q_OBJECT
public:
    /// `port` is a name like ttyACM0 or a path like /dev/pts/3; 8N1, no flow control.
    SerialPortTransport(QString port, int baud = 115200, QObject* parent = nullptr);
    ~SerialPortTransport() override;

    [[nodiscard]] QString name() const override { return portName_; }
    [[nodiscard]] bool isOpen() const override { return port_.isOpen(); }
    [[nodiscard]] int baud() const { return baud_; }
    /// The message a failed open gives for `error` on `port`. Qt's PermissionError is told
    /// apart: a port we could open (or any port, as root) is busy — open or locked by another
    /// process, whose pid is named when its lock file says it; only a port we may not open
    /// names the `dialout` group.
    [[nodiscard]] static QString describeOpenError(QSerialPort::SerialPortError error,
                                                   const QString& port, const QString& detail);

    void open() override;
    void send(const QByteArray& bytes) override;
    void sendNow(const QByteArray& bytes, int timeoutMs = 500) override;
    void close() override;

private:
    void onReadyRead();
    void onError(QSerialPort::SerialPortError error);

    QString portName_;
    int baud_;
    QSerialPort port_;
    bool failing_ = false;
};

} // namespace kw::serial
