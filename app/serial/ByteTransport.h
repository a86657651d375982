#pragma once
/// @file ByteTransport.h
/// @brief The seam between the recorder and the link to a rig: bytes out, timestamped bytes
/// in, open/close, and one report when the link fails. The recorder is given one (a serial
/// port, a pseudo-terminal, a replayed byte stream, a test double) and never builds its own.
#include <QByteArray>
#include <QElapsedTimer>
#include <QObject>
#include <QString>

namespace kw::serial {

/// @brief An abstract byte link to a rig.
///
/// Lives on the thread of its owner (the recorder's, never the GUI's); every call and every
/// signal happens there. The contract every transport keeps:
/// - open() ends in exactly one of opened() and openFailed(reason), possibly before it returns;
/// - bytesArrived() delivers the received bytes in order, cut anywhere, each chunk stamped with
///   now() at its arrival;
/// - when the link breaks while open, the bytes already received are delivered first, then the
///   transport closes itself, emits closed() and then failed(reason), once;
/// - close() on an open transport emits closed(); send() on a closed one does nothing.
class ByteTransport : public QObject {
    Q_OBJECT
public:
    explicit ByteTransport(QObject* parent = nullptr);
    ~ByteTransport() override;

    /// What the link reaches, for messages ("/dev/ttyACM0", "replay of good.rig").
    [[nodiscard]] virtual QString name() const = 0;
    [[nodiscard]] virtual bool isOpen() const = 0;
    /// Seconds on the transport's monotonic clock: what arriving bytes are stamped with.
    [[nodiscard]] double now() const;

    /// Opens the link. Emits opened() or openFailed(reason).
    virtual void open() = 0;
    /// Queues bytes for sending.
    virtual void send(const QByteArray& bytes) = 0;
    /// Sends and waits (up to `timeoutMs`) until the bytes left: SAFE before closing.
    virtual void sendNow(const QByteArray& bytes, int timeoutMs = 500) = 0;
    /// Closes the link (emits closed() if it was open).
    virtual void close() = 0;

signals:
    void opened();
    void openFailed(const QString& reason);
    /// Bytes received, stamped with now() when they arrived.
    void bytesArrived(const QByteArray& bytes, double receivedAt);
    /// The link failed while open; it is closed already.
    void failed(const QString& reason);
    void closed();

private:
    QElapsedTimer clock_;
};

} // namespace kw::serial
