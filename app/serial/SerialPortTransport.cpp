#include "serial/SerialPortTransport.h"

#include <QDir>
#include <QFileInfo>
#include <QLockFile>
#include <QSerialPortInfo>

#include <unistd.h>

namespace kw::serial {

SerialPortTransport::SerialPortTransport(QString port, int baud, QObject* parent)
    : ByteTransport(parent), portName_(std::move(port)), baud_(baud), port_(this) {
    connect(&port_, &QSerialPort::readyRead, this, &SerialPortTransport::onReadyRead);
    connect(&port_, &QSerialPort::errorOccurred, this, &SerialPortTransport::onError);
}

SerialPortTransport::~SerialPortTransport() {
    // No signals into a half-destroyed owner.
    disconnect(&port_, nullptr, this, nullptr);
    if (port_.isOpen())
        port_.close();
}

QString SerialPortTransport::describeOpenError(QSerialPort::SerialPortError error,
                                               const QString& port, const QString& detail) {
    switch (error) {
    case QSerialPort::PermissionError: {
        // Qt says PermissionError both for a device we may not open and for one that another
        // process holds (its lock file, an exclusive open). Only the first is cured by the
        // 'dialout' group, and never for root.
        const QSerialPortInfo info(port);
        const QString device = info.systemLocation().isEmpty() ? port : info.systemLocation();
        const bool mayOpen = ::access(QFile::encodeName(device).constData(), R_OK | W_OK) == 0;
        if (::geteuid() == 0 || mayOpen) {
            QString holder;
            // QSerialPort's lock file: LCK.. and the device path after /dev/, '/' as '_'.
            QString lockName = device.startsWith(QLatin1String("/dev/"))
                                   ? device.mid(5)
                                   : QFileInfo(device).fileName();
            lockName.replace(QLatin1Char('/'), QLatin1Char('_'));
            for (const char* dir : {"/var/lock", "/run/lock", "/tmp", "/var/tmp"}) {
                QLockFile lock(QString::fromLatin1(dir) + QStringLiteral("/LCK..") + lockName);
                qint64 pid = 0;
                QString host, app;
                if (lock.getLockInfo(&pid, &host, &app)) {
                    holder = QStringLiteral(", held by process %1 %2").arg(pid).arg(app);
                    break;
                }
            }
            return QStringLiteral("%1 is busy: another process has it open or locked (%2%3); "
                                  "close that program or choose another port")
                .arg(port, detail, holder);
        }
        return QStringLiteral("permission denied opening %1 (%2): add your user to the "
                              "'dialout' group (sudo usermod -aG dialout $USER) and log in again")
            .arg(port, detail);
    }
    case QSerialPort::DeviceNotFoundError:
        return QStringLiteral("no serial port %1 (%2)").arg(port, detail);
    default:
        return QStringLiteral("cannot open %1: %2").arg(port, detail);
    }
}

void SerialPortTransport::open() {
    if (port_.isOpen())
        close();
    failing_ = false;
    port_.setPortName(portName_);
    port_.setBaudRate(baud_);
    port_.setDataBits(QSerialPort::Data8);
    port_.setParity(QSerialPort::NoParity);
    port_.setStopBits(QSerialPort::OneStop);
    port_.setFlowControl(QSerialPort::NoFlowControl);
    if (!port_.open(QIODevice::ReadWrite)) {
        const QString reason = describeOpenError(port_.error(), portName_, port_.errorString());
        port_.clearError();
        emit openFailed(reason);
        return;
    }
    port_.clear(); // stale bytes from before we opened
    emit opened();
}

void SerialPortTransport::send(const QByteArray& bytes) {
    if (port_.isOpen())
        port_.write(bytes);
}

void SerialPortTransport::sendNow(const QByteArray& bytes, int timeoutMs) {
    if (!port_.isOpen())
        return;
    port_.write(bytes);
    port_.waitForBytesWritten(timeoutMs);
}

void SerialPortTransport::close() {
    if (!port_.isOpen())
        return;
    port_.close();
    emit closed();
}

void SerialPortTransport::onReadyRead() {
    const QByteArray bytes = port_.readAll();
    if (!bytes.isEmpty())
        emit bytesArrived(bytes, now());
}

void SerialPortTransport::onError(QSerialPort::SerialPortError error) {
    if (error == QSerialPort::NoError || error == QSerialPort::TimeoutError || failing_ ||
        !port_.isOpen())
        return;
    failing_ = true;
    // Bytes that arrived before the error are still in the port's buffer: deliver them, the
    // samples in them are whole and belong to the run.
    const QByteArray rest = port_.readAll();
    if (!rest.isEmpty())
        emit bytesArrived(rest, now());
    if (!port_.isOpen())
        return; // those bytes ended the run and its owner closed the port
    const QString reason =
        QStringLiteral("serial port %1 failed: %2").arg(portName_, port_.errorString());
    port_.close();
    port_.clearError();
    emit closed();
    emit failed(reason);
}

} // namespace kw::serial
