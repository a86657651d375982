#include "koopman/protocol/RigDescription.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"
#include "koopman/protocol/FrameWriter.h"

#include <cmath>
#include <set>

namespace koopman::protocol {

namespace {

// Text from the rig as a message shows it: koopman::printable, at most 80 characters (a
// name can never fake a line of output).
std::string shown(const std::string& text) {
    return koopman::printable(text, 80);
}

bool printableAscii(const std::string& text) {
    for (const char c : text) {
        const auto b = static_cast<unsigned char>(c);
        if (b <= 0x20 || b >= 0x7f)
            return false;
    }
    return !text.empty();
}

[[noreturn]] void refuse(const std::string& why, const std::string& payload) {
    throw InputError("rig handshake: " + why + ": " + shown(payload));
}

// What a RIG line's values must be for this host (PROTOCOL.md version 1).
void checkIdentity(const RigIdentity& id, const std::string& payload) {
    if (id.proto != kProtocolVersion)
        refuse("the rig speaks protocol version " + std::to_string(id.proto) +
                   ", this host speaks version " + std::to_string(kProtocolVersion) +
                   " (it asked HELLO " + std::to_string(kProtocolVersion) + ")",
               payload);
    if (!printableAscii(id.name))
        refuse("the rig's name holds characters other than printable ASCII", payload);
    if (!(id.samplePeriod >= kMinSamplePeriod && id.samplePeriod <= kMaxSamplePeriod))
        refuse("ts=" + shown(formatNumber(id.samplePeriod)) +
                   " s is not a plausible sample period (this host records " +
                   "0.001 s to 1 s)",
               payload);
    if (id.inputs < 1 || id.outputs < 1 || id.pressures < 0)
        refuse("a rig needs inputs >= 1, outputs >= 1 and pressures >= 0", payload);
    if (id.inputs + id.pressures + id.outputs > kMaxChannels)
        refuse("more than " + std::to_string(kMaxChannels) +
                   " channels (an S line of them would not fit in 255 bytes)",
               payload);
}

// What a CH line must be: a name that can be a CSV column of the session (printable ASCII,
// no ',' or '"', not the time column 't'), a printable unit, MIN <= MAX.
void checkChannel(const ChannelLine& ch, const std::string& payload) {
    const std::string which = std::string("channel ") + keyword(ch.kind) + " " +
                              std::to_string(ch.index);
    if (!printableAscii(ch.name) || ch.name.find_first_of(",\"") != std::string::npos)
        refuse(which + ": its name '" + shown(ch.name) +
                   "' may hold only printable ASCII characters other than ',' and '\"'",
               payload);
    if (ch.name == "t")
        refuse(which + ": it is named 't', the name of the time column", payload);
    if (!printableAscii(ch.unit))
        refuse(which + ": its unit '" + shown(ch.unit) +
                   "' may hold only printable ASCII characters",
               payload);
    if (!(ch.min <= ch.max))
        refuse(which + " '" + ch.name + "': MIN " + shown(formatNumber(ch.min)) +
                   " is above MAX " + shown(formatNumber(ch.max)),
               payload);
}

} // namespace

bool splitSample(const RigDescription& rig, const Message& sample, SampleValues& out) {
    if (sample.values.size() != rig.sampleWidth())
        return false;
    const auto begin = sample.values.begin();
    const auto m = static_cast<std::ptrdiff_t>(rig.inputs.size());
    const auto p = static_cast<std::ptrdiff_t>(rig.pressures.size());
    out.duties.assign(begin, begin + m);
    out.pressures.assign(begin + m, begin + m + p);
    out.outputs.assign(begin + m + p, sample.values.end());
    return true;
}

bool HandshakeCollector::accept(const Message& message) {
    switch (message.kind) {
    case MessageKind::Rig:
        checkIdentity(message.rig, message.payload);
        description_ = RigDescription{};
        description_.identity = message.rig;
        description_.rigLine = message.payload;
        haveRig_ = true;
        complete_ = false;
        return false;
    case MessageKind::Channel: {
        if (!haveRig_ || complete_)
            return complete_;
        const ChannelLine& ch = message.channel;
        const RigIdentity& id = description_.identity;
        // Kinds come in order (inputs, then pressures, then outputs), each one complete
        // before the next starts, indices counting from 1.
        const int stage = ch.kind == ChannelKind::Input ? 0 : ch.kind == ChannelKind::Pressure ? 1 : 2;
        const bool inputsDone = static_cast<int>(description_.inputs.size()) == id.inputs;
        const bool pressuresDone = static_cast<int>(description_.pressures.size()) == id.pressures;
        const bool earlierDone = stage == 0 ? description_.pressures.empty() &&
                                                  description_.outputs.empty()
                               : stage == 1 ? inputsDone && description_.outputs.empty()
                                            : inputsDone && pressuresDone;
        auto& list = stage == 0 ? description_.inputs
                   : stage == 1 ? description_.pressures : description_.outputs;
        const int limit = stage == 0 ? id.inputs : stage == 1 ? id.pressures : id.outputs;
        if (!earlierDone || ch.index != static_cast<int>(list.size()) + 1 || ch.index > limit)
            refuse("channel line out of order or beyond the RIG counts", message.payload);
        checkChannel(ch, message.payload);
        for (const auto* other : {&description_.inputs, &description_.pressures,
                                  &description_.outputs})
            for (const ChannelLine& o : *other)
                if (o.name == ch.name)
                    refuse(std::string("channel ") + keyword(ch.kind) + " " +
                               std::to_string(ch.index) + " is named '" + ch.name +
                               "' like channel " + keyword(o.kind) + " " +
                               std::to_string(o.index) + " (channel names must differ)",
                           message.payload);
        list.push_back(ch);
        return false;
    }
    case MessageKind::Ready: {
        if (!haveRig_)
            return complete_;
        const RigIdentity& id = description_.identity;
        if (static_cast<int>(description_.inputs.size()) != id.inputs ||
            static_cast<int>(description_.pressures.size()) != id.pressures ||
            static_cast<int>(description_.outputs.size()) != id.outputs)
            throw InputError("rig handshake: READY after " +
                             std::to_string(description_.inputs.size()) + " in, " +
                             std::to_string(description_.pressures.size()) + " p and " +
                             std::to_string(description_.outputs.size()) +
                             " out channels, but the RIG line announced " +
                             std::to_string(id.inputs) + ", " + std::to_string(id.pressures) +
                             " and " + std::to_string(id.outputs) + ": " +
                             shown(description_.rigLine));
        complete_ = true;
        return true;
    }
    default:
        return complete_;
    }
}

} // namespace koopman::protocol
