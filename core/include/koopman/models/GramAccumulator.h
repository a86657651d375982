#pragma once
/// @file GramAccumulator.h
/// @brief Streams G = Σ r_k r_kᵀ and Σ r_k t_kᵀ over blocks of regressor rows (METHOD.md §6,
/// the N ≤ K form).
#include "koopman/Types.h"

namespace koopman {

/// How a block is added to the Gram. Both give the same matrix up to rounding; which is faster
/// depends on the block shape (tests/bench/models measures it).
enum class GramUpdate {
    RankUpdate, ///< DSYRK: the lower triangle only, half the flops
    Gemm        ///< G += RᵀR as a full general product (DGEMM)
};

class GramAccumulator {
public:
    GramAccumulator(Index regressorDim, Index targetDim,
                    GramUpdate update = GramUpdate::RankUpdate);

    /// Adds a block: `regressor` is B x regressorDim, `target` is B x targetDim.
    void add(const Eigen::Ref<const Matrix>& regressor, const Eigen::Ref<const Matrix>& target);

    /// G = RᵀR, both triangles filled.
    [[nodiscard]] Matrix gram() const;
    /// RᵀT (regressorDim x targetDim).
    [[nodiscard]] const Matrix& cross() const { return cross_; }
    /// Rows added so far.
    [[nodiscard]] Index rows() const { return rows_; }

private:
    GramUpdate update_;
    Matrix gram_;
    Matrix cross_;
    Index rows_ = 0;
};

} // namespace koopman
