#pragma once
/// @file BasisPlugin.h
/// @brief The interface a basis plugin implements (a thin QObject factory, Qt's Plug & Paint
/// pattern). Everything it returns is plain C++.
#include "koopman/lifting/Basis.h"

#include <QtPlugin>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>

namespace koopman {

class BasisPlugin {
public:
    virtual ~BasisPlugin() = default;

    /// N_h for p variables and these parameters (ModelConfig::basisArguments(): {"degree",
    /// "seed", "sigma", …}), computed
    /// without building anything (saturating, see dims::).
    [[nodiscard]] virtual std::uint64_t basisDimension(int p, const nlohmann::json& params) const = 0;
    /// True when ψ leaves the degree-one functions out (monomial, hermite): N = N_h + 1.
    [[nodiscard]] virtual bool containsLinearTerms() const = 0;

    /// Builds the basis. Throws InputError naming a bad parameter.
    [[nodiscard]] virtual std::unique_ptr<Basis> create(int p, const nlohmann::json& params) const = 0;
    /// Rebuilds a basis from Basis::toJson() exactly (a saved model).
    [[nodiscard]] virtual std::unique_ptr<Basis> load(const nlohmann::json& saved) const = 0;
};

} // namespace koopman

#define KOOPMAN_BASIS_PLUGIN_IID "org.koopman-workbench.BasisPlugin/1.0"
Q_DECLARE_INTERFACE(koopman::BasisPlugin, KOOPMAN_BASIS_PLUGIN_IID)
