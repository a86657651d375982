#pragma once
/// @file ReplayTransport.h
/// @brief A byte transport that plays a recorded rig byte stream from a file and keeps what
/// the host wrote: how the recorder is driven without a rig (tests, fault replays).
#include "serial/ByteTransport.h"

#include <QTimer>

#include <cstddef>

namespace kw::serial {

/// How a stream is played.
struct ReplayOptions {
    std::size_t chunkBytes = 0; ///< bytes per delivery; 0: the whole stream in one delivery
    int intervalMs = 0;         ///< pause before each delivery, ms (0: as soon as the loop runs)
    /// After the last byte: true, the link breaks (closed(), then failed(), as a pulled
    /// cable); false, it stays open and silent (a rig that stopped talking).
    bool disconnectAtEnd = true;
    QString writtenPath; ///< when set, every byte the host writes is also appended to this file
};

/// @brief Plays the bytes of `file` (exactly as a rig sent them: `PAYLOAD*HH\n` lines, faults
/// and all) to its owner after open(), in chunks, and records every byte written to it.
///
/// The stream does not wait for the host: it is played from open() on, so a stream meant for
/// a recording holds the handshake (RIG, CH…, READY), then the S lines from k = 0, then
/// STOPPED. The recorder reacts to each line as it would to a rig's.
class ReplayTransport : public ByteTransport {
    Q_OBJECT
public:
    explicit ReplayTransport(QString file, ReplayOptions options = {}, QObject* parent = nullptr);
    ~ReplayTransport() override;

    [[nodiscard]] QString name() const override;
    [[nodiscard]] bool isOpen() const override { return open_; }
    /// Everything the host wrote, in order (all opens of this transport).
    [[nodiscard]] const QByteArray& written() const { return written_; }
    /// Bytes of the stream delivered so far.
    [[nodiscard]] std::size_t delivered() const { return position_; }

    /// Reads the whole file; openFailed() naming it when it cannot be read.
    void open() override;
    void send(const QByteArray& bytes) override;
    void sendNow(const QByteArray& bytes, int timeoutMs = 500) override;
    void close() override;

private:
    void deliverNext();

    QString file_;
    ReplayOptions options_;
    QByteArray stream_;
    std::size_t position_ = 0;
    QByteArray written_;
    QTimer timer_;
    bool open_ = false;
};

} // namespace kw::serial
