#pragma once
/// @file FourierKernel.h
/// @brief ψ(a)·ψ(b) of the Fourier basis (METHOD.md §4, §5) in closed form:
///
///     ψ(a)·ψ(b) = aᵀb + Π_i (1 + Σ_{j=1..ρ} cos(2πj (a_i − b_i))),
///
/// since h(a)·h(b) sums, over every product of factors but the all-ones one, the product of the
/// variables' factor pairs f(a_i) f(b_i): Π_i (1 + Σ_j [sin sin + cos cos]) − 1, and the −1
/// cancels ψ's constant. Each variable's sum is evaluated as Σ_j sin(2πj a_i) sin(2πj b_i) +
/// cos(2πj a_i) cos(2πj b_i) from the trigonometric tables of both points (TrigTables.h), the
/// very numbers the features are built from. Cost: p(4ρ + 3) flops an entry, whatever N_h.
#include "koopman/lifting/LiftedKernel.h"

namespace koopman {

class FourierKernel final : public LiftedKernel {
public:
    /// Throws InputError for p < 1 or a degree outside FourierBasis's bounds.
    FourierKernel(int p, int degree);

    [[nodiscard]] std::string id() const override;
    [[nodiscard]] int variables() const override { return p_; }
    [[nodiscard]] std::uint64_t basisSize() const override;
    [[nodiscard]] bool containsLinearTerms() const override { return false; }
    [[nodiscard]] int degree() const { return degree_; }

    /// [v | the trigonometric tables of v] (p + 2pρ columns).
    [[nodiscard]] Index preparedColumns() const override;
    void prepare(const Eigen::Ref<const Matrix>& v, Matrix& prepared) const override;
    void evaluate(const Eigen::Ref<const Matrix>& preparedA,
                  const Eigen::Ref<const Matrix>& preparedB, Eigen::Ref<Matrix> out) const override;
    [[nodiscard]] double flopsPerEntry() const override;
    [[nodiscard]] nlohmann::json toJson() const override;

private:
    int p_;
    int degree_;
};

} // namespace koopman
