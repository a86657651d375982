#pragma once
/// @file MultiIndex.h
/// @brief The graded index set {s ∈ N^w : lo ≤ |s| ≤ hi} of the polynomial and sparse-Fourier
/// families, walked in one fixed order without storing it.
///
/// Order: by total degree |s| ascending, then descending lexicographic within a degree —
/// for w = 3, degree 2: (2,0,0) (1,1,0) (1,0,1) (0,2,0) (0,1,1) (0,0,2). For monomials this
/// reads v1², v1·v2, v1·v3, v2², v2·v3, v3². The order is part of a saved model.
#include <algorithm>
#include <vector>

namespace koopman {

/// Calls `visit(const std::vector<int>& s)` once per multi-index of width `width` with
/// `minDegree ≤ |s| ≤ maxDegree`, in the order above.
template <class Visit>
void forEachGradedMultiIndex(int width, int minDegree, int maxDegree, Visit&& visit) {
    if (width < 1)
        return;
    std::vector<int> s(std::size_t(width), 0);
    for (int degree = minDegree < 0 ? 0 : minDegree; degree <= maxDegree; ++degree) {
        std::fill(s.begin(), s.end(), 0);
        s[0] = degree;
        while (true) {
            visit(static_cast<const std::vector<int>&>(s));
            // Successor in descending lexicographic order at fixed |s|: move one unit from
            // the last non-zero entry before the end one place right, and gather everything
            // behind it there.
            int j = width - 2;
            while (j >= 0 && s[std::size_t(j)] == 0)
                j--;
            if (j < 0)
                break;
            const int tail = s[std::size_t(width - 1)];
            s[std::size_t(width - 1)] = 0;
            s[std::size_t(j)]--;
            s[std::size_t(j + 1)] = tail + 1;
        }
    }
}

} // namespace koopman
