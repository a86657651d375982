#pragma once
/// @file RigDescription.h
/// @brief The rig's identity and channel table as the handshake delivers them.
#include "koopman/protocol/Message.h"

#include <string>
#include <vector>

namespace koopman::protocol {

/// The protocol version this host speaks (`HELLO 1`); a rig must answer `proto=1`.
inline constexpr int kProtocolVersion = 1;
/// The sample periods (`ts`, s) a recording accepts: 1 kHz down to 1 Hz (the recorder calls
/// 3 silent periods a stall and gives a run up after 5 s without a sample).
inline constexpr double kMinSamplePeriod = 0.001;
inline constexpr double kMaxSamplePeriod = 1.0;
/// Most channels (in + p + out) a rig may announce: an S line of them fits in 255 bytes.
inline constexpr int kMaxChannels = 100;

/// What `RIG`, the `CH` lines and `READY` told the host.
struct RigDescription {
    RigIdentity identity;
    std::string rigLine; ///< the `RIG` payload, verbatim (sessions store it)
    std::vector<ChannelLine> inputs;
    std::vector<ChannelLine> pressures;
    std::vector<ChannelLine> outputs;

    /// Values after `k t_ms` in an `S` line: duties, pressures, outputs.
    [[nodiscard]] std::size_t sampleWidth() const {
        return inputs.size() + pressures.size() + outputs.size();
    }
};

/// A sample split by the channel table.
struct SampleValues {
    std::vector<double> duties;
    std::vector<double> pressures;
    std::vector<double> outputs;
};

/// Splits an `S` message's values; false when their number is not sampleWidth().
[[nodiscard]] bool splitSample(const RigDescription& rig, const Message& sample, SampleValues& out);

/// @brief Collects the handshake (`RIG`, `CH` …, `READY`) into a RigDescription.
///
/// A `RIG` line (re)starts it; `CH` lines before any `RIG` are ignored (left over from an
/// earlier exchange). Throws koopman::InputError ("rig handshake: <why>: <line>", the line's
/// non-printable bytes shown as \xNN) for: a `RIG` line whose proto is not kProtocolVersion,
/// whose ts is outside kMinSamplePeriod…kMaxSamplePeriod, whose name is not printable ASCII,
/// with inputs < 1, outputs < 1, pressures < 0 or more than kMaxChannels channels; a `CH`
/// line out of order (inputs, then pressures, then outputs, each counting from 1), whose name
/// is not printable ASCII, holds ',' or '"', is `t` or repeats another channel's, whose unit
/// is not printable ASCII, or whose MIN is above its MAX; `READY` with a channel table that
/// does not match the `RIG` counts.
class HandshakeCollector {
public:
    /// Feeds one message of any kind; true once `READY` completed the description.
    bool accept(const Message& message);
    [[nodiscard]] bool complete() const { return complete_; }
    [[nodiscard]] const RigDescription& description() const { return description_; }

private:
    RigDescription description_;
    bool haveRig_ = false;
    bool complete_ = false;
};

} // namespace koopman::protocol
