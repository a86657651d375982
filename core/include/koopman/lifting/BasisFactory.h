#pragma once
/// @file BasisFactory.h
/// @brief What the engine asks of a basis family: its size without building it, and the
/// basis itself. Plain C++ (no Qt): runFit, the sweep and saved models see only this; the Qt
/// plugin interface (koopman/plugin/BasisPlugin.h) is one way to hand one out.
#include "koopman/lifting/Basis.h"
#include "koopman/lifting/LiftedKernel.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>

namespace koopman {

class BasisFactory {
public:
    virtual ~BasisFactory() = default;

    /// N_h for p variables and these parameters (ModelConfig::basisArguments(): {"degree",
    /// "seed", "sigma", …}), computed
    /// without building anything (saturating, see dims::).
    [[nodiscard]] virtual std::uint64_t basisDimension(int p,
                                                       const nlohmann::json& params) const = 0;
    /// True when ψ leaves the degree-one functions out (monomial, hermite): N = N_h + 1.
    [[nodiscard]] virtual bool containsLinearTerms() const = 0;

    /// Builds the basis. Throws InputError naming a bad parameter.
    [[nodiscard]] virtual std::unique_ptr<Basis> create(int p,
                                                        const nlohmann::json& params) const = 0;
    /// Rebuilds a basis from Basis::toJson() exactly (a saved model).
    [[nodiscard]] virtual std::unique_ptr<Basis> load(const nlohmann::json& saved) const = 0;
    /// The closed-form inner product ψ(a)·ψ(b) of the basis create(p, params) would build,
    /// or null when the family has none (the kernel route of a fit, docs/kernel-route.md).
    /// Cheap: nothing of the basis is built. Throws InputError naming a bad parameter.
    [[nodiscard]] virtual std::unique_ptr<LiftedKernel>
    createKernel(int /*p*/, const nlohmann::json& /*params*/) const {
        return nullptr;
    }
};

} // namespace koopman
