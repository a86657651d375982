#pragma once
/// @file RigIdentityText.h
/// @brief The rig's identity in words for the Serial panel: name, protocol (and firmware when
/// the rig says it), sample period, and every channel with its unit and range — instead of
/// the raw `RIG …` protocol line.
#include "koopman/protocol/RigDescription.h"

#include <QString>

namespace kw {

/// Several short lines (plain text): "soft3d-virtual · protocol 1 · Ts 0.1 s (10 Hz)", then
/// one line each for inputs, pressures and outputs ("Inputs: duty1 51.2–102.4 counts, …").
/// Keys of the `RIG` line this version does not know (a firmware version, say) are shown too.
[[nodiscard]] QString describeRig(const koopman::protocol::RigDescription& rig);

} // namespace kw
