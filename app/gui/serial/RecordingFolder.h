#pragma once
/// @file RecordingFolder.h
/// @brief Where the Serial panel proposes to record when the open session is not the rig's
/// (its channels or sample period differ, as the demo session's do from a virtual arm's):
/// a folder beside it, named after the rig, made from the rig on the first run.
#include <QString>

#include <functional>

namespace kw {

/// The rig's name as a folder name: letters, digits, '-' and '_' kept, anything else '-'
/// ("soft2d" stays, "arm #2" → "arm--2"); "rig" when nothing is left.
[[nodiscard]] QString rigFolderStem(const QString& rigName);

/// The first of `<stem>-recordings`, `<stem>-recordings-2`, `-3` … that does not exist yet or
/// that `fits` accepts (an earlier proposal already recorded into), in the folder that holds
/// `current` — or, when that folder is not writable (an installed demo), in `fallbackParent`.
[[nodiscard]] QString proposeRecordingFolder(const QString& current, const QString& rigName,
                                             const QString& fallbackParent,
                                             const std::function<bool(const QString&)>& fits);

} // namespace kw
