#include "koopman/models/BatchRollout.h"

#include "koopman/Error.h"

#include <algorithm>
#include <string>

namespace koopman {

namespace {

/// First row of `y` (B x n) that is non-finite or beyond the bound, or -1.
Index firstBadRow(const Matrix& y) {
    for (Index r = 0; r < y.rows(); ++r) {
        const auto row = y.row(r);
        if (!row.allFinite() || row.cwiseAbs().maxCoeff() > kDivergenceBound)
            return r;
    }
    return -1;
}

} // namespace

Matrix shiftRows(const DelayEmbedding& embedding, const Matrix& zeta, const Matrix& yNext,
                 const Matrix& u) {
    Matrix next(zeta.rows(), zeta.cols());
    for (Index r = 0; r < zeta.rows(); ++r)
        next.row(r) = embedding.shift(zeta.row(r).transpose(), yNext.row(r).transpose(),
                                      u.row(r).transpose())
                          .transpose();
    return next;
}

void checkPartShape(const Part& part, int outputs, int inputs, const char* modelId) {
    if (part.y.cols() != outputs || part.u.cols() != inputs || part.u.rows() != part.y.rows())
        throw InputError("run '" + part.run + "' (part from row " + std::to_string(part.firstRow) +
                         "): " + std::to_string(part.u.cols()) + " inputs and " +
                         std::to_string(part.y.cols()) + " outputs, but the " + modelId +
                         " model was built for " + std::to_string(inputs) + " inputs and " +
                         std::to_string(outputs) + " outputs");
}

Trajectory simulateBatch(BatchStepper& stepper, const Part& part, const DelayEmbedding& embedding) {
    const Index k = part.y.rows();
    const Index d = embedding.delays;
    Trajectory out;
    out.y = part.y;
    out.first = std::min<Index>(d + 1, k);
    if (k < d + 2)
        return out; // nothing to predict: the part is no longer than its initial window

    Matrix zeta = embedding.at(part.y, part.u, d).transpose();
    stepper.start(zeta);
    Matrix yNext;
    for (Index row = d; row + 1 < k; ++row) {
        const bool finite = stepper.step(part.u.row(row), yNext);
        if (!finite || firstBadRow(yNext) >= 0) {
            out.diverged = true;
            out.divergedAt = row + 1;
            out.y.bottomRows(k - row - 1) = part.y.bottomRows(k - row - 1);
            return out;
        }
        out.y.row(row + 1) = yNext.row(0);
    }
    return out;
}

Trajectory predictAheadBatch(BatchStepper& stepper, const Part& part,
                             const DelayEmbedding& embedding, int horizon, Index batchRows) {
    if (horizon < 1)
        throw InputError("horizon: must be >= 1, got " + std::to_string(horizon));
    const Index k = part.y.rows();
    const Index d = embedding.delays;
    Trajectory out;
    out.y = part.y;
    out.first = std::min<Index>(d + horizon, k);
    const Index lastStart = k - 1 - horizon;
    Matrix yNext;
    for (Index j0 = d; j0 <= lastStart; j0 += batchRows) {
        const Index count = std::min(batchRows, lastStart - j0 + 1);
        stepper.start(embedding.rows(part.y, part.u, j0, j0 + count - 1));
        for (int s = 0; s < horizon; ++s) {
            const bool finite = stepper.step(part.u.middleRows(j0 + s, count), yNext);
            const Index bad = finite ? firstBadRow(yNext) : 0;
            if (bad >= 0) {
                out.diverged = true;
                out.divergedAt = j0 + bad + s + 1;
                out.y = part.y;
                return out;
            }
        }
        out.y.middleRows(j0 + horizon, count) = yNext;
    }
    return out;
}

} // namespace koopman
