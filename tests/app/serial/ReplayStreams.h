#pragma once
// Rig byte streams for the replay transport, built line by line with the protocol's own
// writer: a handshake, S lines (whole, CRC-bad or left out), rig errors, STOPPED, noise.
// `sent` keeps the S lines a receiver can take whole, in order: what a recording of the stream
// must hold. Header-only test support of tests/app/serial.
#include "koopman/protocol/FrameParser.h"
#include "koopman/protocol/FrameWriter.h"

#include <QByteArray>
#include <QFile>
#include <QString>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace kwtest {

class RigStream {
public:
    /// A one-chamber rig like soft2d: ts 0.1 s, duty 51.2…153.6, one pressure, one output.
    RigStream() {
        identity_.proto = 1;
        identity_.name = "replay-rig";
        identity_.samplePeriod = 0.1;
        identity_.inputs = identity_.pressures = identity_.outputs = 1;
    }

    [[nodiscard]] const koopman::protocol::RigIdentity& identity() const { return identity_; }
    [[nodiscard]] static double dutyMin() { return 51.2; }
    [[nodiscard]] static double dutyMax() { return 153.6; }

    /// RIG, the CH lines, READY.
    RigStream& handshake() {
        using koopman::protocol::ChannelKind;
        append(koopman::protocol::rigLine(identity_));
        append(koopman::protocol::channelLine(
            {ChannelKind::Input, 1, "duty", "counts", dutyMin(), dutyMax()}));
        append(
            koopman::protocol::channelLine({ChannelKind::Pressure, 1, "chamber", "kPa", 0, 100}));
        append(koopman::protocol::channelLine({ChannelKind::Output, 1, "angle", "deg", -10, 120}));
        return append(koopman::protocol::readyLine());
    }
    /// S k with values of its own (duty in range, pressure, output), t_ms = 100·k.
    RigStream& sample(std::uint32_t k) {
        const std::string line = sampleText(k);
        sent_.push_back(
            *koopman::protocol::FrameParser::parseLine(line.substr(0, line.size() - 1), nullptr));
        return append(line);
    }
    /// S k with the values of sample k but the rig time `tMs` (a clock that repeats, goes
    /// backwards or jumps).
    RigStream& sampleAt(std::uint32_t k, double tMs) {
        const std::string line = sampleText(k, tMs);
        sent_.push_back(
            *koopman::protocol::FrameParser::parseLine(line.substr(0, line.size() - 1), nullptr));
        return append(line);
    }
    /// Any payload, framed with its right CRC (a hand-made handshake line, say).
    RigStream& line(const std::string& payload) {
        return append(koopman::protocol::frame(payload));
    }
    RigStream& samples(std::uint32_t from, std::uint32_t to) { // [from, to)
        for (std::uint32_t k = from; k < to; ++k)
            sample(k);
        return *this;
    }
    /// S k with its CRC xor 0x5A (the payload intact), as `koopman-cli rig --corrupt-every`.
    RigStream& corruptSample(std::uint32_t k) {
        std::string line = sampleText(k);
        const std::size_t star = line.rfind('*');
        const unsigned crc =
            static_cast<unsigned>(std::stoul(line.substr(star + 1, 2), nullptr, 16));
        char hex[3];
        std::snprintf(hex, sizeof hex, "%02X", crc ^ 0x5Au);
        line.replace(star + 1, 2, hex);
        return append(line);
    }
    RigStream& rigError(int code, const std::string& text) {
        return append(koopman::protocol::errorLine(code, text));
    }
    RigStream& stopped() { return append(koopman::protocol::stoppedLine()); }
    /// Raw bytes, unframed (an Arduino's reset noise).
    RigStream& noise(const std::string& raw) {
        bytes_.append(raw.data(), static_cast<qsizetype>(raw.size()));
        return *this;
    }

    [[nodiscard]] const QByteArray& bytes() const { return bytes_; }
    /// The whole S lines of the stream, in order.
    [[nodiscard]] const std::vector<koopman::protocol::Message>& sent() const { return sent_; }

    /// Writes the stream to `path`; false when it cannot.
    bool save(const QString& path) const {
        QFile f(path);
        return f.open(QIODevice::WriteOnly | QIODevice::Truncate) &&
               f.write(bytes_) == bytes_.size();
    }

private:
    static std::string sampleText(std::uint32_t k) { return sampleText(k, 100.0 * k); }
    static std::string sampleText(std::uint32_t k, double tMs) {
        const double duty = dutyMin() + 10.24 * (k % 10);
        const double pressure = 0.125 + 0.5 * (k % 1000);
        const double angle = -3.75 + 1.1 * (k % 1000);
        return koopman::protocol::sampleLine(k, tMs, {duty}, {pressure}, {angle});
    }
    RigStream& append(const std::string& line) {
        bytes_.append(line.data(), static_cast<qsizetype>(line.size()));
        return *this;
    }

    koopman::protocol::RigIdentity identity_;
    QByteArray bytes_;
    std::vector<koopman::protocol::Message> sent_;
};

/// The lines a host wrote (its bytes parsed), in order.
inline std::vector<koopman::protocol::Message> hostLines(const QByteArray& written) {
    koopman::protocol::FrameParser parser;
    return parser.feed(
        std::string_view(written.constData(), static_cast<std::size_t>(written.size())));
}

} // namespace kwtest
