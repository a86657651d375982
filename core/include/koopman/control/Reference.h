#pragma once
/// @file Reference.h
/// @brief A reference trajectory for closed-loop control: CONTRACT.md's REF.csv, a header
/// `t,<output names…>` and one row per sample at the session's Ts.
#include "koopman/Types.h"
#include "koopman/data/Channel.h"

#include <filesystem>

namespace koopman {

/// @brief r_k for k = 0 … K−1 (one row per sample, the outputs' units).
struct Reference {
    Matrix values; ///< K x n

    [[nodiscard]] Index samples() const { return values.rows(); }
    /// r_k; past the end the last value is held (METHOD.md §10).
    [[nodiscard]] RowVector at(Index k) const;
    /// Rows r_{k+1} … r_{k+horizon}, the preview one plan sees.
    [[nodiscard]] Matrix preview(Index k, int horizon) const;
};

/// Reads REF.csv for a model with `outputs` at sample period `ts`. Throws InputError naming
/// the file (and row and column where one is at fault) for what the CSV reader refuses (a
/// missing file, non-numbers, NaN, a ragged row), a header that is not `t` followed by the
/// outputs' names in order, and a `t` column that is not k·Ts (within 0.1 % of Ts).
[[nodiscard]] Reference readReferenceCsv(const std::filesystem::path& file,
                                         const ChannelList& outputs, double ts);

} // namespace koopman
