#include "koopman/protocol/FrameParser.h"

#include "koopman/rig_protocol.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace koopman::protocol {
namespace {

namespace rp = koopman::rigproto;

// Splits a checked payload into its space-separated fields (the freestanding splitter, on a
// local copy so the payload stays intact for the message).
bool splitPayload(const std::string& payload, std::vector<std::string>& fields) {
    char buffer[rp::kMaxLine + 2];
    std::memcpy(buffer, payload.data(), payload.size());
    buffer[payload.size()] = '\0';
    char* parts[rp::kMaxLine];
    const int count = rp::splitFields(buffer, parts, static_cast<int>(rp::kMaxLine));
    if (count <= 0)
        return false;
    fields.assign(parts, parts + count);
    return true;
}

bool parseDouble(const std::string& text, double& value) {
    const char* first = text.data();
    const char* last = first + text.size();
    if (first != last && *first == '+')
        return false;
    const auto [end, ec] = std::from_chars(first, last, value, std::chars_format::general);
    return ec == std::errc() && end == last && std::isfinite(value);
}

bool parseInt(const std::string& text, int& value) {
    const char* first = text.data();
    const char* last = first + text.size();
    const auto [end, ec] = std::from_chars(first, last, value);
    return ec == std::errc() && end == last;
}

bool parseIndex(const std::string& text, std::uint32_t& value) {
    return rp::parseUnsigned(text.c_str(), &value);
}

bool parseNumbers(const std::vector<std::string>& fields, std::size_t from,
                  std::vector<double>& values) {
    values.clear();
    for (std::size_t i = from; i < fields.size(); ++i) {
        double v = 0.0;
        if (!parseDouble(fields[i], v))
            return false;
        values.push_back(v);
    }
    return true;
}

// The form of a RIG line: every key present, each value of its type. What the values mean
// (protocol version, ts, channel counts) is the handshake's to check (HandshakeCollector), so
// that a rig announcing ts=0 or proto=2 is refused with that reason, not dropped as noise.
bool parseRig(const std::vector<std::string>& fields, RigIdentity& rig) {
    bool proto = false, name = false, ts = false, inputs = false, pressures = false,
         outputs = false;
    for (std::size_t i = 1; i < fields.size(); ++i) {
        const auto eq = fields[i].find('=');
        if (eq == std::string::npos || eq == 0)
            return false;
        const std::string key = fields[i].substr(0, eq);
        const std::string value = fields[i].substr(eq + 1);
        if (key == "proto")
            proto = parseInt(value, rig.proto);
        else if (key == "name")
            name = !value.empty() && (rig.name = value, true);
        else if (key == "ts")
            ts = parseDouble(value, rig.samplePeriod);
        else if (key == "inputs")
            inputs = parseInt(value, rig.inputs);
        else if (key == "pressures")
            pressures = parseInt(value, rig.pressures);
        else if (key == "outputs")
            outputs = parseInt(value, rig.outputs);
        // Keys a newer rig adds are ignored (PROTOCOL.md: extend, never change).
    }
    return proto && name && ts && inputs && pressures && outputs;
}

bool parseChannel(const std::vector<std::string>& fields, ChannelLine& ch) {
    if (fields.size() != 7)
        return false;
    if (fields[1] == "in")
        ch.kind = ChannelKind::Input;
    else if (fields[1] == "p")
        ch.kind = ChannelKind::Pressure;
    else if (fields[1] == "out")
        ch.kind = ChannelKind::Output;
    else
        return false;
    ch.name = fields[3];
    ch.unit = fields[4];
    // Index order, names and MIN <= MAX are the handshake's to check (HandshakeCollector).
    return parseInt(fields[2], ch.index) && parseDouble(fields[5], ch.min) &&
           parseDouble(fields[6], ch.max);
}

// Fills the kind-specific members from the fields; false: bad arguments.
bool parseFields(const std::vector<std::string>& fields, Message& m) {
    const std::string& key = fields[0];
    const std::size_t n = fields.size();
    struct Bare {
        const char* keyword;
        MessageKind kind;
    };
    static const Bare bare[] = {{"START", MessageKind::Start},     {"STOP", MessageKind::Stop},
                                {"SAFE", MessageKind::Safe},       {"PING", MessageKind::Ping},
                                {"READY", MessageKind::Ready},     {"STOPPED", MessageKind::Stopped},
                                {"PONG", MessageKind::Pong}};
    for (const Bare& b : bare) {
        if (key == b.keyword) {
            m.kind = b.kind;
            return n == 1;
        }
    }
    if (key == "HELLO") {
        m.kind = MessageKind::Hello;
        return n == 2 && parseInt(fields[1], m.version) && m.version >= 1;
    }
    if (key == "U") {
        m.kind = MessageKind::Update;
        return n >= 3 && parseIndex(fields[1], m.k) && parseNumbers(fields, 2, m.values);
    }
    if (key == "S") {
        m.kind = MessageKind::Sample;
        return n >= 4 && parseIndex(fields[1], m.k) && parseDouble(fields[2], m.tMs) &&
               parseNumbers(fields, 3, m.values);
    }
    if (key == "RIG") {
        m.kind = MessageKind::Rig;
        return parseRig(fields, m.rig);
    }
    if (key == "CH") {
        m.kind = MessageKind::Channel;
        return parseChannel(fields, m.channel);
    }
    if (key == "E") {
        m.kind = MessageKind::Error;
        if (n < 2 || !parseInt(fields[1], m.errorCode))
            return false;
        for (std::size_t i = 2; i < n; ++i)
            m.text += (i > 2 ? " " : "") + fields[i];
        return true;
    }
    m.kind = MessageKind::Unknown;
    return true;
}

Rejection fromStatus(int status) {
    switch (status) {
    case rp::kFrameEmpty: return Rejection::Empty;
    case rp::kFrameTooLong: return Rejection::TooLong;
    case rp::kFrameNoCrc: return Rejection::NoCrc;
    case rp::kFrameBadHex: return Rejection::BadHex;
    default: return Rejection::BadCrc;
    }
}

} // namespace

const char* describe(Rejection why) {
    switch (why) {
    case Rejection::Empty: return "empty line";
    case Rejection::TooLong: return "line longer than 255 bytes";
    case Rejection::NoCrc: return "no *HH checksum";
    case Rejection::BadHex: return "checksum not two upper-case hex digits";
    case Rejection::BadCrc: return "bad CRC";
    case Rejection::BadArguments: return "bad arguments";
    }
    return "rejected";
}

std::optional<Message> FrameParser::parseLine(std::string_view line, Rejection* why) {
    const int status = rp::checkFrame(line.data(), line.size());
    if (status < 0) {
        if (why)
            *why = fromStatus(status);
        return std::nullopt;
    }
    Message m;
    m.payload.assign(line.data(), static_cast<std::size_t>(status));
    std::vector<std::string> fields;
    if (!splitPayload(m.payload, fields) || !parseFields(fields, m)) {
        if (why)
            *why = Rejection::BadArguments;
        return std::nullopt;
    }
    return m;
}

std::vector<Message> FrameParser::feed(std::string_view bytes, double receivedAt) {
    std::vector<Message> out;
    for (const char c : bytes) {
        if (c != '\n') {
            // Keep at most one byte beyond the limit: enough to know the line is too long.
            if (partial_.size() <= rp::kMaxLine + 1)
                partial_.push_back(c);
            else
                overflow_ = true;
            continue;
        }
        Rejection why = Rejection::TooLong;
        std::optional<Message> m;
        if (!overflow_)
            m = parseLine(partial_, &why);
        if (m) {
            m->receivedAt = receivedAt;
            ++(m->kind == MessageKind::Unknown ? counts_.unknown : counts_.accepted);
            out.push_back(std::move(*m));
        } else {
            ++counts_.malformed;
            lastRejected_ = std::make_pair(partial_, why);
        }
        partial_.clear();
        overflow_ = false;
    }
    return out;
}

void FrameParser::reset() {
    partial_.clear();
    overflow_ = false;
}

const char* keyword(MessageKind kind) {
    switch (kind) {
    case MessageKind::Hello: return "HELLO";
    case MessageKind::Start: return "START";
    case MessageKind::Update: return "U";
    case MessageKind::Stop: return "STOP";
    case MessageKind::Safe: return "SAFE";
    case MessageKind::Ping: return "PING";
    case MessageKind::Rig: return "RIG";
    case MessageKind::Channel: return "CH";
    case MessageKind::Ready: return "READY";
    case MessageKind::Sample: return "S";
    case MessageKind::Stopped: return "STOPPED";
    case MessageKind::Pong: return "PONG";
    case MessageKind::Error: return "E";
    case MessageKind::Unknown: break;
    }
    return "?";
}

const char* keyword(ChannelKind kind) {
    switch (kind) {
    case ChannelKind::Input: return "in";
    case ChannelKind::Pressure: return "p";
    case ChannelKind::Output: return "out";
    }
    return "?";
}

} // namespace koopman::protocol
