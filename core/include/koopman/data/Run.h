#pragma once
#include "koopman/Types.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace koopman {

enum class RunRole { Train, Test, Split };

/// @brief One recorded experiment: K samples of time, inputs, outputs and aux channels.
///
/// `role == Split` means samples [0, split) train and [split, K) test (METHOD.md §1).
/// `gaps` are 0-based rows i after which samples are missing. `extra` keeps every key of the
/// run's session.json entry this version does not interpret (e.g. `recording`), so a
/// save never loses them.
struct Run {
    std::string name;
    std::string file; ///< relative to the session folder (forward slashes)
    RunRole role = RunRole::Train;
    std::size_t split = 0; ///< only meaningful for RunRole::Split
    std::vector<std::size_t> gaps;
    Vector t;     ///< K
    Matrix u;     ///< K x m
    Matrix y;     ///< K x n
    Matrix aux;   ///< K x a (may have 0 columns)
    nlohmann::json extra = nlohmann::json::object();
    /// Why the run can not be used (its file is missing, unreadable or breaks METHOD.md §1),
    /// one printable line naming the file and place; empty for a usable run. An unusable run
    /// keeps its name, file, role and extra (a save writes them back) but holds no samples,
    /// so no part, fit or prediction uses it. Set by loading and validateSession, not saved.
    std::string problem;

    [[nodiscard]] Index samples() const { return t.size(); }
    [[nodiscard]] bool usable() const { return problem.empty(); }
};

} // namespace koopman
