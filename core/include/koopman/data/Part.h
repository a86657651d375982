#pragma once
#include "koopman/Types.h"
#include "koopman/data/Session.h"

#include <string>
#include <vector>

namespace koopman {

enum class PartRole { Train, Test };

/// @brief A contiguous stretch of one run with no split or gap inside (METHOD.md §1).
///
/// Every part is treated as a run of its own: its own k0 = d, no snapshot pair and no
/// simulation across a cut. Holds copies of its rows (parts are small next to a fit).
struct Part {
    std::string run;        ///< name of the run it comes from
    PartRole role = PartRole::Train;
    Index firstRow = 0;     ///< row of the run where the part starts
    Vector t;               ///< K
    Matrix u;               ///< K x m
    Matrix y;               ///< K x n

    [[nodiscard]] Index samples() const { return t.size(); }
};

/// Cuts every run of the session into parts at its split index and its gaps and returns the
/// parts of the given role, in run order then row order.
[[nodiscard]] std::vector<Part> partsOf(const Session& session, PartRole role);

/// The sample counts of partsOf(session, role), in the same order, without copying rows.
[[nodiscard]] std::vector<Index> partLengths(const Session& session, PartRole role);

} // namespace koopman
