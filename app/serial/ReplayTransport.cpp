#include "serial/ReplayTransport.h"

#include <QFile>

#include <algorithm>

namespace kw::serial {

ReplayTransport::ReplayTransport(QString file, ReplayOptions options, QObject* parent)
    : ByteTransport(parent), file_(std::move(file)), options_(std::move(options)), timer_(this) {
    timer_.setSingleShot(true);
    connect(&timer_, &QTimer::timeout, this, &ReplayTransport::deliverNext);
}

ReplayTransport::~ReplayTransport() = default;

QString ReplayTransport::name() const {
    return QStringLiteral("replay of %1").arg(file_);
}

void ReplayTransport::open() {
    if (open_)
        close();
    QFile in(file_);
    if (!in.open(QIODevice::ReadOnly)) {
        emit openFailed(
            QStringLiteral("cannot open replay file %1: %2").arg(file_, in.errorString()));
        return;
    }
    stream_ = in.readAll();
    position_ = 0;
    open_ = true;
    emit opened();
    if (open_) // opened() may have been answered with close()
        timer_.start(std::max(0, options_.intervalMs));
}

void ReplayTransport::deliverNext() {
    if (!open_)
        return;
    const auto total = static_cast<std::size_t>(stream_.size());
    const std::size_t size = options_.chunkBytes == 0
                                 ? total - position_
                                 : std::min(options_.chunkBytes, total - position_);
    if (size > 0) {
        const QByteArray chunk =
            stream_.mid(static_cast<qsizetype>(position_), static_cast<qsizetype>(size));
        position_ += size;
        emit bytesArrived(chunk, now());
        if (!open_)
            return; // the chunk ended the recording
    }
    if (position_ < total) {
        timer_.start(std::max(0, options_.intervalMs));
        return;
    }
    if (!options_.disconnectAtEnd)
        return;
    open_ = false;
    emit closed();
    emit failed(QStringLiteral("%1 ended after %2 bytes (the link is gone, as a pulled cable)")
                    .arg(name())
                    .arg(position_));
}

void ReplayTransport::send(const QByteArray& bytes) {
    if (!open_)
        return;
    written_.append(bytes);
    if (options_.writtenPath.isEmpty())
        return;
    QFile out(options_.writtenPath);
    if (out.open(QIODevice::WriteOnly | QIODevice::Append))
        out.write(bytes);
}

void ReplayTransport::sendNow(const QByteArray& bytes, int) {
    send(bytes);
}

void ReplayTransport::close() {
    if (!open_)
        return;
    open_ = false;
    timer_.stop();
    emit closed();
}

} // namespace kw::serial
