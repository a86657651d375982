// The rig protocol from the host's side (PROTOCOL.md): bytes cut into chunks at arbitrary
// places, framed and CRC-checked by FrameParser, a handshake collected from them, and every
// sample split against the rig's channel table and sequenced by its k. The parser and the
// sequencer never throw (a rig's bytes are counted as malformed, never trusted); the
// handshake refuses a rig it can not record from with an InputError, which ends the run.
#include "FuzzSupport.h"

#include "koopman/protocol/FrameParser.h"
#include "koopman/protocol/RigDescription.h"
#include "koopman/protocol/SampleSequencer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes = kwfuzz::asView(data, size);
    koopman::protocol::FrameParser parser;
    koopman::protocol::HandshakeCollector handshake;
    koopman::protocol::SampleSequencer sequencer;
    // The first byte picks the chunk length, so that lines arrive in pieces.
    const std::size_t chunk = size > 0 ? 1 + data[0] % 64 : 1;
    return kwfuzz::expectOnlyDocumentedErrors([&] {
        for (std::size_t at = 0; at < bytes.size(); at += chunk)
            for (const auto& message : parser.feed(bytes.substr(at, chunk), double(at))) {
                if (!handshake.complete()) {
                    handshake.accept(message);
                    continue;
                }
                koopman::protocol::SampleValues values;
                if (message.kind == koopman::protocol::MessageKind::Sample &&
                    koopman::protocol::splitSample(handshake.description(), message, values))
                    (void)sequencer.next(message.k);
            }
        (void)parser.counts();
    });
}
