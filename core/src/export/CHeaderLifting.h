#pragma once
/// @file CHeaderLifting.h
/// @brief ψ(v) = [v; h̃(v); 1] (METHOD.md §4–§5) as C code, read from the basis's own
/// description in MODEL.json (its toJson: exponent vectors, sin/cos multipliers, Gaussian
/// centres and σ), with the per-variable tables and the order of the factors of each product
/// that the core's evaluation uses (PolynomialBasis, TrigTables, FourierBasis), so that a
/// double build reproduces the core's numbers.
#include "CHeaderText.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace koopman::cheader {

class Lifting {
public:
    enum class Family { Monomial, Hermite, Gaussian, Fourier, SparseFourier };

    /// Reads `basis` (MODEL.json's model.basis) for p variables; refuses another plugin's
    /// basis, InputError naming the field for a malformed one.
    Lifting(const nlohmann::json& basis, int p);

    /// N = p + |h̃| + 1.
    [[nodiscard]] int dimension() const { return p_ + functions() + 1; }
    /// |h̃|.
    [[nodiscard]] int functions() const;
    /// Entries of the per-variable table (0: the basis needs none).
    [[nodiscard]] int tableSize() const;
    /// "monomial, degree 2 (9 functions in h~)" for the comment block.
    [[nodiscard]] std::string description() const;

    /// The term tables (or the Gaussian centres and σ²).
    void emitConstants(Text& t) const;
    /// `static inline void <P>_lift(<P>_state* s, const KW_REAL* v, KW_REAL* psi)`.
    void emitLift(Text& t) const;

private:
    Family family_ = Family::Monomial;
    std::string id_;
    int p_ = 0;
    int degree_ = 1;
    /// Each product of h̃ as table columns, in the core's order of multiplication.
    std::vector<std::vector<std::uint32_t>> terms_;
    std::vector<double> centers_; ///< Gaussian: degree x p, row-major
    double sigma_ = 1.0;
};

} // namespace koopman::cheader
