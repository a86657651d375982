#include "koopman/data/Part.h"

#include <algorithm>

namespace koopman {

namespace {

/// Row indices where a new part starts, plus K at the end: 0, every gap row + 1, the split.
std::vector<Index> cutsOf(const Run& run) {
    const Index k = run.samples();
    std::vector<Index> cuts{0, k};
    for (std::size_t gap : run.gaps)
        cuts.push_back(static_cast<Index>(gap) + 1);
    if (run.role == RunRole::Split)
        cuts.push_back(static_cast<Index>(run.split));
    // Validation rejects cuts outside (0, K); clamping keeps an unvalidated session safe.
    for (Index& c : cuts)
        c = std::clamp<Index>(c, 0, k);
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    return cuts;
}

PartRole roleOfRows(const Run& run, Index firstRow) {
    switch (run.role) {
    case RunRole::Train:
        return PartRole::Train;
    case RunRole::Test:
        return PartRole::Test;
    case RunRole::Split:
        return firstRow < static_cast<Index>(run.split) ? PartRole::Train : PartRole::Test;
    }
    return PartRole::Train;
}

} // namespace

std::vector<Part> partsOf(const Session& session, PartRole role) {
    std::vector<Part> parts;
    for (const Run& run : session.runs) {
        const std::vector<Index> cuts = cutsOf(run);
        for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
            const Index first = cuts[i];
            const Index count = cuts[i + 1] - first;
            if (count <= 0 || roleOfRows(run, first) != role)
                continue;
            Part part;
            part.run = run.name;
            part.role = role;
            part.firstRow = first;
            part.t = run.t.segment(first, count);
            part.u = run.u.middleRows(first, count);
            part.y = run.y.middleRows(first, count);
            parts.push_back(std::move(part));
        }
    }
    return parts;
}

std::vector<Index> partLengths(const Session& session, PartRole role) {
    std::vector<Index> lengths;
    for (const Run& run : session.runs) {
        const std::vector<Index> cuts = cutsOf(run);
        for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
            const Index count = cuts[i + 1] - cuts[i];
            if (count > 0 && roleOfRows(run, cuts[i]) == role)
                lengths.push_back(count);
        }
    }
    return lengths;
}

} // namespace koopman
