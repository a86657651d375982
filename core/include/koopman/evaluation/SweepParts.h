#pragma once
/// @file SweepParts.h
/// @brief A sweep spread over machines (docs/cluster.md): each shard I of N fits the cells at
/// positions k ≡ I−1 (mod N) of the documented order and writes a PART.json; the merge checks
/// that the parts are all N shards of one grid on one session, each exactly once, and
/// rebuilds the SweepResult the unsharded sweep would have produced: the same cells in the
/// same order, the best marks chosen over all cells by the same ranking, the models of the
/// best cells and baselines (saved in the parts) rebuilt through their plugins.
#include "koopman/data/Session.h"
#include "koopman/evaluation/Sweep.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace koopman {

/// The `format` and `version` of PART.json.
inline constexpr const char* kSweepPartFormat = "koopman-sweep-part";
inline constexpr int kSweepPartVersion = 1;

/// PART.json of a shard's result (runSweep with request.shard): the shard, the grid
/// (toJson(request)), `sessionIdentity` (what the merge compares: the caller's hashes of the
/// session files), the planned number of cells, and per cell its position, label, `fit` JSON
/// and, where the shard kept it (its best cells and baselines), the saved model
/// (savedModelJson). `workbenchVersion` and `commandLine` are recorded for provenance.
[[nodiscard]] nlohmann::json sweepPartJson(const SweepResult& shard, const Session& session,
                                           const nlohmann::json& sessionIdentity,
                                           const std::string& workbenchVersion,
                                           const std::string& commandLine);

/// One PART.json as read, and the file it came from (for messages).
struct SweepPartFile {
    std::string file;
    nlohmann::json document;
};

/// The session identity all `parts` share; throws InputError naming the file of a part that
/// is not a PART.json, or that ran on another session than the first part.
[[nodiscard]] nlohmann::json commonSessionIdentity(const std::vector<SweepPartFile>& parts);

/// The merge. Throws InputError, one line naming the file, for: a document that is not a
/// PART.json of this version; a grid (request without `jobs`) or session identity that
/// differs from the first part's; a shard count that differs; a shard given twice; a shard
/// missing; a cancelled shard; a part whose cells are not exactly its shard's; a cell whose
/// `fit` JSON does not read back to the same JSON; a saved model that does not load.
/// `request.jobs` and the cells' timings are the parts' own; `seconds` is the sum of the
/// shards' wall times.
[[nodiscard]] SweepResult mergeSweepParts(const std::vector<SweepPartFile>& parts,
                                          const PluginLookup& plugins);

} // namespace koopman
