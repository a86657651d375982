#pragma once
/// @file CoreBases.h
/// @brief The five basis families of METHOD.md §4 by id, for the core's suites: each is the
/// same FamilyBasisFactory a basis plugin instantiates (plugins/bases/*), over the Qt-free
/// BasisFactory, so a suite tests the real factories without loading a plugin. Qt-free, so
/// that the core-only build's check can use it too.
#include "koopman/Error.h"
#include "koopman/lifting/FamilyBasisFactory.h"
#include "koopman/lifting/FourierBasis.h"
#include "koopman/lifting/GaussianBasis.h"
#include "koopman/lifting/HermiteBasis.h"
#include "koopman/lifting/MonomialBasis.h"
#include "koopman/lifting/SparseFourierBasis.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace kwtest::core_bases {

/// The factory of `id`, or null.
inline const koopman::BasisFactory* find(const std::string& id) {
    using namespace koopman;
    // The LinearTerms flags are those of the plugins: ψ leaves the degree-one terms of the
    // polynomial families out.
    static const FamilyBasisFactory<MonomialBasis, true> monomial;
    static const FamilyBasisFactory<HermiteBasis, true> hermite;
    static const FamilyBasisFactory<GaussianBasis, false> gaussian;
    static const FamilyBasisFactory<FourierBasis, false> fourier;
    static const FamilyBasisFactory<SparseFourierBasis, false> sparseFourier;
    static const std::map<std::string, const BasisFactory*> byId{
        {MonomialBasis::kId, &monomial},
        {HermiteBasis::kId, &hermite},
        {GaussianBasis::kId, &gaussian},
        {FourierBasis::kId, &fourier},
        {SparseFourierBasis::kId, &sparseFourier}};
    const auto it = byId.find(id);
    return it == byId.end() ? nullptr : it->second;
}

/// "monomial", "hermite", "gaussian", "fourier", "sparse-fourier".
inline std::vector<std::string> ids() {
    return {koopman::MonomialBasis::kId, koopman::HermiteBasis::kId, koopman::GaussianBasis::kId,
            koopman::FourierBasis::kId, koopman::SparseFourierBasis::kId};
}

/// The factory of `id`; InputError for an unknown id (as runFit words it).
inline const koopman::BasisFactory& get(const std::string& id) {
    if (const koopman::BasisFactory* f = find(id))
        return *f;
    throw koopman::InputError("unknown basis '" + id + "'");
}

inline std::uint64_t dimension(const std::string& id, int p, const nlohmann::json& params) {
    return get(id).basisDimension(p, params);
}

inline bool containsLinearTerms(const std::string& id) {
    return get(id).containsLinearTerms();
}

inline std::unique_ptr<koopman::Basis> create(const std::string& id, int p,
                                              const nlohmann::json& params) {
    return get(id).create(p, params);
}

/// Rebuilds from Basis::toJson(), by the factory its "id" names.
inline std::unique_ptr<koopman::Basis> load(const nlohmann::json& saved) {
    if (!saved.is_object() || !saved.contains("id") || !saved["id"].is_string())
        throw koopman::InputError("saved basis: field 'id' is missing or not a string");
    return get(saved["id"].get<std::string>()).load(saved);
}

} // namespace kwtest::core_bases
