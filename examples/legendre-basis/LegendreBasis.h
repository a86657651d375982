#pragma once
/// @file LegendreBasis.h
/// @brief Products of Legendre polynomials ∏ P_{s_i}(v_i) over the monomial index set
/// 1 ≤ |s| ≤ ρ, on the workbench's scaled variables (each in [−1, 1], where the P_k are
/// orthogonal). N_h = C(p+ρ, ρ) − 1; as for the monomial and Hermite bases, ψ leaves the
/// degree-one terms out (P_1(v) = v), so h̃ holds the terms with 2 ≤ |s| ≤ ρ.
///
/// Written against the installed SDK only (koopman/lifting/Basis.h and friends): no library
/// of the workbench is linked.
#include "koopman/Types.h"
#include "koopman/lifting/Basis.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace legendre {

class LegendreBasis final : public koopman::Basis {
public:
    static constexpr const char* kId = "legendre";
    static constexpr int kMaxDegree = 12;
    /// Largest N_h built: a size beyond any fit's memory is refused before allocating.
    static constexpr std::uint64_t kMaxFunctions = std::uint64_t{1} << 24;

    /// N_h = C(p+ρ, ρ) − 1 (saturating), without building anything; checks the parameters
    /// like create().
    [[nodiscard]] static std::uint64_t dimension(int p, const nlohmann::json& params);
    /// params {"degree"} (other keys, such as "seed", are ignored). InputError naming a bad
    /// parameter, RefusedError when N_h exceeds kMaxFunctions.
    [[nodiscard]] static std::unique_ptr<LegendreBasis> create(int p, const nlohmann::json& params);
    /// Rebuilds from toJson(), checking the saved exponents against this build's order.
    [[nodiscard]] static std::unique_ptr<LegendreBasis> load(const nlohmann::json& saved);

    [[nodiscard]] std::string id() const override { return kId; }
    [[nodiscard]] int variables() const override { return p_; }
    [[nodiscard]] koopman::Index size() const override { return size_; }
    [[nodiscard]] bool containsLinearTerms() const override { return true; }
    void evaluate(const Eigen::Ref<const koopman::Matrix>& v,
                  Eigen::Ref<koopman::Matrix> out) const override;
    /// {"id", "variables", "parameters": {"degree"}, "order", "exponents": [s of each h̃ term]}
    [[nodiscard]] nlohmann::json toJson() const override;

private:
    LegendreBasis(int p, int degree);

    int p_;
    int degree_;
    koopman::Index size_;
    /// The exponent vectors of h̃ in the graded order (koopman/lifting/MultiIndex.h).
    std::vector<std::vector<int>> exponents_;
};

} // namespace legendre
