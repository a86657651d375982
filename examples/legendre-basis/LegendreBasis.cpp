#include "LegendreBasis.h"

#include "koopman/Error.h"
#include "koopman/lifting/MultiIndex.h"

#include <limits>

namespace legendre {

namespace {

using koopman::Index;
using koopman::InputError;
using koopman::Matrix;

std::string prefix() {
    return std::string("basis '") + LegendreBasis::kId + "': ";
}

/// ρ from params["degree"]: required, an integer in [1, kMaxDegree].
int degreeOf(const nlohmann::json& params) {
    if (!params.is_object() || !params.contains("degree"))
        throw InputError(prefix() + "parameter 'degree' is required");
    const auto& d = params["degree"];
    if (!d.is_number_integer() || d.get<long long>() < 1 ||
        d.get<long long>() > LegendreBasis::kMaxDegree)
        throw InputError(prefix() + "parameter 'degree' must be an integer in 1…" +
                         std::to_string(LegendreBasis::kMaxDegree) + ", got " + d.dump());
    return d.get<int>();
}

void checkVariables(int p) {
    if (p < 1)
        throw InputError(prefix() + "needs at least one variable, got p = " + std::to_string(p));
}

/// C(p+ρ, ρ) − 1, saturating at UINT64_MAX: C(p+k, k) = C(p+k−1, k−1)·(p+k)/k stays an
/// integer at every step.
std::uint64_t polynomialCount(int p, int degree) {
    constexpr std::uint64_t saturated = std::numeric_limits<std::uint64_t>::max();
    std::uint64_t c = 1;
    for (int k = 1; k <= degree; ++k) {
        const std::uint64_t factor = std::uint64_t(p) + std::uint64_t(k);
        if (c > saturated / factor)
            return saturated;
        c = c * factor / std::uint64_t(k);
    }
    return c - 1;
}

} // namespace

std::uint64_t LegendreBasis::dimension(int p, const nlohmann::json& params) {
    checkVariables(p);
    return polynomialCount(p, degreeOf(params));
}

std::unique_ptr<LegendreBasis> LegendreBasis::create(int p, const nlohmann::json& params) {
    const std::uint64_t functions = dimension(p, params);
    if (functions > kMaxFunctions)
        throw koopman::RefusedError(prefix() + "p = " + std::to_string(p) + " and degree " +
                                    std::to_string(degreeOf(params)) + " give more than " +
                                    std::to_string(kMaxFunctions) + " functions");
    return std::unique_ptr<LegendreBasis>(new LegendreBasis(p, degreeOf(params)));
}

std::unique_ptr<LegendreBasis> LegendreBasis::load(const nlohmann::json& saved) {
    const std::string where = "saved basis '" + std::string(kId) + "': ";
    if (!saved.is_object() || saved.value("id", std::string()) != kId)
        throw InputError(where + "field 'id' is not '" + kId + "'");
    if (!saved.contains("variables") || !saved["variables"].is_number_integer())
        throw InputError(where + "field 'variables' is missing or not an integer");
    if (!saved.contains("parameters") || !saved["parameters"].is_object())
        throw InputError(where + "field 'parameters' is missing or not an object");
    auto basis = create(saved["variables"].get<int>(), saved["parameters"]);
    if (!saved.contains("exponents") || saved["exponents"] != nlohmann::json(basis->exponents_))
        throw InputError(where + "field 'exponents' is missing or not this build's order for p = " +
                         std::to_string(basis->p_) + " and degree " +
                         std::to_string(basis->degree_));
    return basis;
}

LegendreBasis::LegendreBasis(int p, int degree)
    : p_(p), degree_(degree), size_(Index(polynomialCount(p, degree))) {
    koopman::forEachGradedMultiIndex(p, 2, degree,
                                     [&](const std::vector<int>& s) { exponents_.push_back(s); });
}

void LegendreBasis::evaluate(const Eigen::Ref<const Matrix>& v, Eigen::Ref<Matrix> out) const {
    if (v.cols() != p_ || out.rows() != v.rows() || out.cols() != liftedSize())
        throw InputError(prefix() + "evaluate needs v of B x " + std::to_string(p_) +
                         " and out of B x " + std::to_string(liftedSize()) + ", got v " +
                         std::to_string(v.rows()) + " x " + std::to_string(v.cols()) + ", out " +
                         std::to_string(out.rows()) + " x " + std::to_string(out.cols()));
    // tables column i·(ρ+1) + k holds P_k(v_i), by Bonnet's recursion
    // (k+1) P_{k+1}(x) = (2k+1) x P_k(x) − k P_{k−1}(x), P_0 = 1, P_1 = x.
    const Index stride = degree_ + 1;
    Matrix tables(v.rows(), Index(p_) * stride);
    for (Index i = 0; i < p_; ++i) {
        const Index c = i * stride;
        tables.col(c).setOnes();
        tables.col(c + 1) = v.col(i);
        for (Index k = 1; k < degree_; ++k)
            tables.col(c + k + 1) =
                ((2.0 * double(k) + 1.0) * v.col(i).array() * tables.col(c + k).array() -
                 double(k) * tables.col(c + k - 1).array()) /
                (double(k) + 1.0);
    }
    for (std::size_t t = 0; t < exponents_.size(); ++t) {
        auto column = out.col(Index(t));
        column.setOnes();
        for (Index i = 0; i < p_; ++i)
            if (const int s = exponents_[t][std::size_t(i)]; s > 0)
                column.array() *= tables.col(i * stride + s).array();
    }
}

nlohmann::json LegendreBasis::toJson() const {
    return {{"id", kId},
            {"variables", p_},
            {"parameters", {{"degree", degree_}}},
            {"order", "h~ = terms of total degree 2..degree; by degree, then descending "
                      "lexicographic exponents"},
            {"exponents", exponents_}};
}

} // namespace legendre
