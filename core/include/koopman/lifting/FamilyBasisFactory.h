#pragma once
/// @file FamilyBasisFactory.h
/// @brief The whole of a built-in basis factory: forwarding BasisFactory to a family's static
/// dimension/create/load. Qt-free; the Qt plugins instantiate it over their plugin interface
/// (koopman/plugin/BasisPluginAdapter.h), tests and Qt-free hosts over BasisFactory itself.
#include "koopman/lifting/BasisFactory.h"

#include <memory>
#include <type_traits>

namespace koopman {

namespace detail {
/// True when `Family` has a static kernel(p, params) (a closed-form ψ(a)·ψ(b)).
template <class Family, class = void> struct HasKernel : std::false_type {};
template <class Family>
struct HasKernel<Family, std::void_t<decltype(Family::kernel(0, nlohmann::json()))>>
    : std::true_type {};
} // namespace detail

/// `Family` provides static dimension(p, params), create(p, params) and load(saved), and
/// optionally kernel(p, params) (BasisFactory::createKernel);
/// `LinearTerms` is true for the families whose degree-one terms ψ leaves out. `Interface`
/// is the abstract class implemented: BasisFactory, or an interface derived from it (the Qt
/// plugin interface), so that one class answers for both without a second copy.
template <class Family, bool LinearTerms, class Interface = BasisFactory>
class FamilyBasisFactory : public Interface {
    static_assert(std::is_base_of_v<BasisFactory, Interface>,
                  "FamilyBasisFactory implements BasisFactory or an interface derived from it");

public:
    [[nodiscard]] std::uint64_t basisDimension(int p, const nlohmann::json& params) const override {
        return Family::dimension(p, params);
    }
    [[nodiscard]] bool containsLinearTerms() const override { return LinearTerms; }
    [[nodiscard]] std::unique_ptr<Basis> create(int p,
                                                const nlohmann::json& params) const override {
        return Family::create(p, params);
    }
    [[nodiscard]] std::unique_ptr<Basis> load(const nlohmann::json& saved) const override {
        return Family::load(saved);
    }
    [[nodiscard]] std::unique_ptr<LiftedKernel>
    createKernel(int p, const nlohmann::json& params) const override {
        if constexpr (detail::HasKernel<Family>::value)
            return Family::kernel(p, params);
        else
            return BasisFactory::createKernel(p, params);
    }
};

} // namespace koopman
