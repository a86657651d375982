#pragma once
/// @file FourierBasis.h
/// @brief All products ∏_i f_i(v_i), f_i ∈ {1, sin(2πj·v_i), cos(2πj·v_i) : j = 1 … ρ}, except
/// the all-ones product (METHOD.md §4); N_h = (1+2ρ)^p − 1.
///
/// Order: a mixed-radix count. Variable i's factor has a code c_i ∈ {0 … 2ρ}: 0 is 1,
/// 2j − 1 is sin(2πj·v_i), 2j is cos(2πj·v_i). Function number n = Σ c_i (2ρ+1)^{i−1}
/// (v_1 the fastest digit), n = 1 … (2ρ+1)^p − 1, is column n − 1 of h. The first 2ρ
/// functions are therefore sin(2πv_1), cos(2πv_1), sin(4πv_1), … of v_1 alone.
#include "koopman/lifting/Basis.h"
#include "koopman/lifting/LiftedKernel.h"

#include <memory>

namespace koopman {

class FourierBasis final : public Basis {
public:
    static constexpr const char* kId = "fourier";
    static constexpr int kMaxDegree = 12;

    [[nodiscard]] static std::uint64_t dimension(int p, const nlohmann::json& params);
    /// params {"degree"}. Nothing is enumerated: the walk is implicit in the order.
    [[nodiscard]] static std::unique_ptr<FourierBasis> create(int p, const nlohmann::json& params);
    /// Rebuilds from toJson(), checking the saved multiplier vectors against the order above.
    [[nodiscard]] static std::unique_ptr<FourierBasis> load(const nlohmann::json& saved);
    /// The closed-form ψ(a)·ψ(b) of this basis (FourierKernel.h), params {"degree"}.
    [[nodiscard]] static std::unique_ptr<LiftedKernel> kernel(int p, const nlohmann::json& params);

    [[nodiscard]] std::string id() const override { return kId; }
    [[nodiscard]] int variables() const override { return p_; }
    [[nodiscard]] Index size() const override { return size_; }
    [[nodiscard]] bool containsLinearTerms() const override { return false; }
    [[nodiscard]] int degree() const { return degree_; }

    /// Builds the products by the mixed-radix walk, reusing the partial product of the slow
    /// digits: about 1.25 column multiplications a function instead of p.
    void evaluate(const Eigen::Ref<const Matrix>& v, Eigen::Ref<Matrix> out) const override;
    /// {"id", "variables", "parameters": {"degree"}, "order", "sin": [a of each function],
    ///  "cos": [b of each function]}: function n is ∏ sin(2π a_i v_i) ∏ cos(2π b_i v_i),
    ///  with at most one of a_i, b_i non-zero.
    [[nodiscard]] nlohmann::json toJson() const override;

private:
    FourierBasis(int p, int degree);

    int p_;
    int degree_;
    Index size_;
};

} // namespace koopman
