#include "CHeaderLifting.h"

#include <cmath>

namespace koopman::cheader {

namespace {

using nlohmann::json;

/// The integer vectors of `basis[key]`: one of `p` entries in 0..max per term.
std::vector<std::vector<int>> vectorsOf(const json& basis, const char* key, int p, int max) {
    const std::string field = std::string("model.basis.") + key;
    if (!basis.contains(key) || !basis[key].is_array())
        bad(field, "is missing or not an array");
    std::vector<std::vector<int>> out;
    for (std::size_t t = 0; t < basis[key].size(); ++t) {
        const json& row = basis[key][t];
        const std::string at = field + "[" + std::to_string(t) + "]";
        if (!row.is_array() || int(row.size()) != p)
            bad(at, "is not a list of " + std::to_string(p) + " integers");
        std::vector<int> v;
        for (const json& x : row) {
            if (!x.is_number_integer() || x.get<long long>() < 0 || x.get<long long>() > max)
                bad(at, "holds a value outside 0.." + std::to_string(max));
            v.push_back(x.get<int>());
        }
        out.push_back(std::move(v));
    }
    return out;
}

// The per-variable tables, as the core fills them (MonomialBasis/HermiteBasis::fillTables,
// trig::fill): column i*R + k - 1 holds v_i^k or H_k(v_i); column i*2R + 2(j-1) holds
// sin(2 pi j v_i) and the next one cos(2 pi j v_i), with x = (2 pi j) v_i.
constexpr const char* kMonomialTable = R"(    for (i = 0; i < @U@_VARIABLES; ++i) {
        s->table[i * @U@_DEGREE] = v[i];
        for (k = 1; k < @U@_DEGREE; ++k)
            s->table[i * @U@_DEGREE + k] = s->table[i * @U@_DEGREE + k - 1] * v[i];
    }
)";
constexpr const char* kHermiteTable = R"(    for (i = 0; i < @U@_VARIABLES; ++i) {
        const KW_REAL two_x = KW_LITERAL(2.0) * v[i];
        s->table[i * @U@_DEGREE] = two_x; /* H_1 = 2x; H_{k+1} = 2x H_k - 2k H_{k-1}, H_0 = 1 */
        for (k = 1; k < @U@_DEGREE; ++k)
            s->table[i * @U@_DEGREE + k] =
                k == 1 ? two_x * s->table[i * @U@_DEGREE] - KW_LITERAL(2.0)
                       : two_x * s->table[i * @U@_DEGREE + k - 1] -
                             (KW_LITERAL(2.0) * (KW_REAL)k) * s->table[i * @U@_DEGREE + k - 2];
    }
)";
constexpr const char* kTrigTable = R"(    for (i = 0; i < @U@_VARIABLES; ++i)
        for (k = 1; k <= @U@_DEGREE; ++k) {
            const KW_REAL x = (KW_LITERAL(6.2831853071795862) * (KW_REAL)k) * v[i];
            s->table[i * 2 * @U@_DEGREE + 2 * (k - 1)] = KW_SIN(x);
            s->table[i * 2 * @U@_DEGREE + 2 * (k - 1) + 1] = KW_COS(x);
        }
)";
// Each product multiplied left to right in the order of its columns (ProductTerms::evaluate;
// FourierBasis folds from the last variable down, and the columns are listed that way).
constexpr const char* kProducts = R"(    for (k = 0; k < @U@_TERMS; ++k) {
        uint32_t f = @U@_TERM_START[k];
        KW_REAL product = s->table[@U@_TERM_COLUMN[f]];
        for (++f; f < @U@_TERM_START[k + 1]; ++f)
            product *= s->table[@U@_TERM_COLUMN[f]];
        psi[@U@_VARIABLES + k] = product;
    }
)";
// GaussianBasis::evaluate: exp(-(sum_j (v_j - c_j)^2 / sigma^2)).
constexpr const char* kGaussian = R"(    (void)s;
    for (k = 0; k < @U@_DEGREE; ++k) {
        KW_REAL distance = KW_LITERAL(0.0);
        for (i = 0; i < @U@_VARIABLES; ++i) {
            const KW_REAL e = v[i] - @U@_CENTERS[k][i];
            distance += e * e;
        }
        psi[@U@_VARIABLES + k] = KW_EXP(-(distance / @U@_SIGMA2));
    }
)";

} // namespace

Lifting::Lifting(const json& basis, int p) : p_(p) {
    if (!basis.is_object() || !basis.contains("id") || !basis["id"].is_string())
        bad("model.basis.id", "is missing");
    id_ = basis["id"].get<std::string>();
    if (id_ == "monomial")
        family_ = Family::Monomial;
    else if (id_ == "hermite")
        family_ = Family::Hermite;
    else if (id_ == "gaussian")
        family_ = Family::Gaussian;
    else if (id_ == "fourier")
        family_ = Family::Fourier;
    else if (id_ == "sparse-fourier")
        family_ = Family::SparseFourier;
    else
        refuse("basis '" + id_ +
               "' is not one of monomial, hermite, gaussian, fourier, "
               "sparse-fourier");
    if (!basis.contains("variables") || basis["variables"] != p)
        bad("model.basis.variables", "must be p = " + std::to_string(p));
    const json& params = basis.contains("parameters") ? basis["parameters"] : json();
    if (!params.is_object() || !params.contains("degree") ||
        !params["degree"].is_number_integer() || params["degree"].get<long long>() < 1 ||
        params["degree"].get<long long>() > 100000)
        bad("model.basis.parameters.degree", "is missing or out of range");
    degree_ = params["degree"].get<int>();

    const auto sinColumn = [&](int i, int j) {
        return std::uint32_t(i * 2 * degree_ + 2 * (j - 1));
    };
    switch (family_) {
    case Family::Monomial:
    case Family::Hermite:
        for (const auto& s : vectorsOf(basis, "exponents", p, degree_)) {
            std::vector<std::uint32_t> columns;
            int total = 0;
            for (int i = 0; i < p; ++i)
                if (s[std::size_t(i)] > 0) {
                    columns.push_back(std::uint32_t(i * degree_ + s[std::size_t(i)] - 1));
                    total += s[std::size_t(i)];
                }
            if (total < 2 || total > degree_)
                bad("model.basis.exponents", "lists a term of total degree " +
                                                 std::to_string(total) + ", expected 2.." +
                                                 std::to_string(degree_));
            terms_.push_back(std::move(columns));
        }
        break;
    case Family::Fourier:
    case Family::SparseFourier: {
        const auto a = vectorsOf(basis, "sin", p, degree_);
        const auto b = vectorsOf(basis, "cos", p, degree_);
        if (a.size() != b.size())
            bad("model.basis.cos",
                "lists " + std::to_string(b.size()) + " terms, 'sin' " + std::to_string(a.size()));
        for (std::size_t t = 0; t < a.size(); ++t) {
            std::vector<std::uint32_t> columns;
            const bool fourier = family_ == Family::Fourier;
            for (int k = 0; k < p; ++k) {
                const int i = fourier ? p - 1 - k : k;
                const int ai = a[t][std::size_t(i)], bi = b[t][std::size_t(i)];
                if (fourier && ai > 0 && bi > 0)
                    bad("model.basis.sin", "term " + std::to_string(t) +
                                               " has both a sine and "
                                               "a cosine of variable " +
                                               std::to_string(i + 1));
                if (ai > 0)
                    columns.push_back(sinColumn(i, ai));
                if (bi > 0)
                    columns.push_back(sinColumn(i, bi) + 1);
            }
            if (columns.empty())
                bad("model.basis.sin", "term " + std::to_string(t) + " is the constant");
            terms_.push_back(std::move(columns));
        }
        break;
    }
    case Family::Gaussian: {
        if (!basis.contains("sigma") || !basis["sigma"].is_number() ||
            !(basis["sigma"].get<double>() > 0.0))
            bad("model.basis.sigma", "is missing or not positive");
        sigma_ = basis["sigma"].get<double>();
        const json& list = basis.contains("centers") ? basis["centers"] : json();
        if (!list.is_array() || int(list.size()) != degree_)
            bad("model.basis.centers", "must hold " + std::to_string(degree_) + " centres");
        for (std::size_t c = 0; c < list.size(); ++c) {
            if (!list[c].is_array() || int(list[c].size()) != p)
                bad("model.basis.centers[" + std::to_string(c) + "]",
                    "is not a list of " + std::to_string(p) + " numbers");
            for (const json& x : list[c]) {
                if (!x.is_number())
                    bad("model.basis.centers[" + std::to_string(c) + "]", "holds a non-number");
                centers_.push_back(x.get<double>());
            }
        }
        break;
    }
    }
}

int Lifting::functions() const {
    return family_ == Family::Gaussian ? degree_ : int(terms_.size());
}

int Lifting::tableSize() const {
    if (family_ == Family::Gaussian || terms_.empty())
        return 0;
    const bool trig = family_ == Family::Fourier || family_ == Family::SparseFourier;
    return p_ * degree_ * (trig ? 2 : 1);
}

std::string Lifting::description() const {
    std::string text = id_ + ", degree " + std::to_string(degree_) + " (" +
                       std::to_string(functions()) + " functions in h~";
    if (family_ == Family::Gaussian) {
        char sigma[40];
        std::snprintf(sigma, sizeof sigma, "%.17g", sigma_);
        text += std::string(", sigma ") + sigma;
    }
    return text + ")";
}

void Lifting::emitConstants(Text& t) const {
    t.define("DEGREE", degree_, "the basis degree (Gaussian: the number of centres)");
    if (family_ == Family::Gaussian) {
        t.matrix("CENTERS", degree_, p_, centers_, "the Gaussian centres, one row each");
        t.code("static const KW_ROM KW_REAL @U@_SIGMA2 = " +
               Text::literal(sigma_ * sigma_, "sigma") + "; /* sigma^2 */\n");
        t.blank();
        return;
    }
    t.define("TERMS", long(terms_.size()), "products in h~");
    if (terms_.empty()) {
        t.blank();
        return;
    }
    t.define("TABLE", tableSize(), "entries of the per-variable table");
    std::vector<std::uint32_t> start{0}, columns;
    for (const auto& term : terms_) {
        columns.insert(columns.end(), term.begin(), term.end());
        start.push_back(std::uint32_t(columns.size()));
    }
    t.indices(
        "TERM_START", start,
        "product k multiplies the table entries TERM_COLUMN[TERM_START[k] .. TERM_START[k+1]-1]");
    t.indices("TERM_COLUMN", columns, "");
    t.blank();
}

void Lifting::emitLift(Text& t) const {
    t.code(R"(/* psi(v) = [v; h~(v); 1] (METHOD.md section 5) */
static inline void @P@_lift(@P@_state* s, const KW_REAL* v, KW_REAL* psi) {
    int i;
)");
    if (family_ != Family::Gaussian && terms_.empty()) {
        t.code("    (void)s;\n");
    } else {
        t.code("    int k;\n");
    }
    t.code(R"(    for (i = 0; i < @U@_VARIABLES; ++i)
        psi[i] = v[i];
)");
    if (family_ == Family::Gaussian) {
        t.code(kGaussian);
    } else if (!terms_.empty()) {
        t.code(family_ == Family::Monomial  ? kMonomialTable
               : family_ == Family::Hermite ? kHermiteTable
                                            : kTrigTable);
        t.code(kProducts);
    }
    t.code(R"(    psi[@U@_LIFTED_DIM - 1] = KW_LITERAL(1.0);
}

)");
}

} // namespace koopman::cheader
