#pragma once
/// @file RunFiles.h
/// @brief Where a run's CSV lives inside its session folder (private to koopman_data).
#include "koopman/data/Session.h"

#include <filesystem>
#include <string>
#include <vector>

namespace koopman::detail {

/// folder / run.file, after checking that the file stays inside the folder (no absolute
/// path, no `..` climbing out, no symbolic link on the way leading out of the resolved
/// folder). Throws InputError naming the run and the file, never what the file holds.
[[nodiscard]] std::filesystem::path runFilePath(const std::filesystem::path& folder,
                                                const Run& run);

/// The `file` of every run as saveSession writes it: the run's own, or `runs/<name>.csv`
/// (the name reduced to letters, digits, '-', '_', '.'; made unique when two names collide).
[[nodiscard]] std::vector<std::string> assignRunFiles(const Session& session);

/// A run recorded from a rig whose recording has not ended well (`recording.complete` false):
/// its last line may be torn and it may have no sample yet (CONTRACT.md).
[[nodiscard]] bool isIncompleteRecording(const Run& run);

/// Marks `run` unusable with `reason` (made printable) and drops its samples, keeping the
/// channel counts of `session` (Run::problem).
void markUnusable(const Session& session, Run& run, const std::string& reason);

/// "<folder>/<file>: run 'name'" (or "<source>: run 'name'" for a run without a file): how
/// every message about a run starts.
[[nodiscard]] std::string runPlace(const Session& session, const Run& run);

} // namespace koopman::detail
