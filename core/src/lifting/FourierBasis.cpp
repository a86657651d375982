#include "koopman/lifting/FourierBasis.h"

#include "koopman/Error.h"
#include "koopman/lifting/BasisParameters.h"
#include "koopman/lifting/Dimensions.h"
#include "koopman/lifting/FourierKernel.h"
#include "koopman/lifting/ProductTerms.h"
#include "koopman/lifting/TrigTables.h"

#include <algorithm>
#include <vector>

namespace koopman {

namespace {

/// Advances the mixed-radix counter (digit 0 fastest) and returns the highest digit changed.
int increment(std::vector<int>& digit, int radix) {
    int top = 0;
    while (digit[std::size_t(top)] == radix - 1)
        digit[std::size_t(top++)] = 0;
    ++digit[std::size_t(top)];
    return top;
}

using ConstColumn = Eigen::Map<const Eigen::ArrayXd>;

} // namespace

std::uint64_t FourierBasis::dimension(int p, const nlohmann::json& params) {
    basis_params::checkVariables(p, kId);
    return dims::fourier(p, basis_params::degree(params, kId, kMaxDegree));
}

std::unique_ptr<FourierBasis> FourierBasis::create(int p, const nlohmann::json& params) {
    basis_params::checkVariables(p, kId);
    const int degree = basis_params::degree(params, kId, kMaxDegree);
    basis_params::refuseIfTooLarge(dims::fourier(p, degree), p, degree, kId);
    return std::unique_ptr<FourierBasis>(new FourierBasis(p, degree));
}

std::unique_ptr<LiftedKernel> FourierBasis::kernel(int p, const nlohmann::json& params) {
    basis_params::checkVariables(p, kId);
    return std::make_unique<FourierKernel>(p, basis_params::degree(params, kId, kMaxDegree));
}

FourierBasis::FourierBasis(int p, int degree)
    : p_(p), degree_(degree), size_(Index(dims::fourier(p, degree))) {}

void FourierBasis::evaluate(const Eigen::Ref<const Matrix>& v, Eigen::Ref<Matrix> out) const {
    basis_params::checkEvaluateShapes(kId, p_, size_, v.rows(), v.cols(), out.rows(), out.cols());
    const int radix = 2 * degree_ + 1;
    Matrix tables;
    Matrix partial;
    std::vector<int> digit(static_cast<std::size_t>(p_));
    // level[k] is the product of the factors of variables k … p−1 for the current digits,
    // nullptr while all of them are 1; it points into `tables` (one factor), into
    // `partial` (a product) or at the level above (a factor 1). level[p] is always 1.
    std::vector<const double*> level(std::size_t(p_) + 1);
    for (Index r0 = 0; r0 < v.rows(); r0 += kRowChunk) {
        const Index rows = std::min(kRowChunk, v.rows() - r0);
        trig::fill(v.middleRows(r0, rows), degree_, tables);
        partial.resize(rows, p_);
        std::fill(digit.begin(), digit.end(), 0);
        std::fill(level.begin(), level.end(), nullptr);
        // Code c ≥ 1 of variable i is table column i·2ρ + c − 1 (TrigTables' layout).
        const auto factor = [&](int i, int code) {
            return tables.col(Index(i) * 2 * degree_ + code - 1).data();
        };
        auto block = out.middleRows(r0, rows);
        for (Index n = 0; n < size_; ++n) {
            const int top = increment(digit, radix);
            for (int k = top; k >= 1; k--) {
                const double* above = level[std::size_t(k) + 1];
                const int code = digit[std::size_t(k)];
                if (code == 0) {
                    level[std::size_t(k)] = above;
                } else if (above == nullptr) {
                    level[std::size_t(k)] = factor(k, code);
                } else {
                    Eigen::Map<Eigen::ArrayXd>(partial.col(k).data(), rows) =
                        ConstColumn(above, rows) * ConstColumn(factor(k, code), rows);
                    level[std::size_t(k)] = partial.col(k).data();
                }
            }
            // Variable 0's factor goes straight into the output column; `above` and the
            // code are not both "1" since the all-ones product is not in h.
            const double* above = level[1];
            const int code = digit[0];
            auto column = block.col(n).array();
            if (code == 0)
                column = ConstColumn(above, rows);
            else if (above == nullptr)
                column = ConstColumn(factor(0, code), rows);
            else
                column = ConstColumn(above, rows) * ConstColumn(factor(0, code), rows);
        }
    }
}

nlohmann::json FourierBasis::toJson() const {
    const int radix = 2 * degree_ + 1;
    nlohmann::json sines = nlohmann::json::array();
    nlohmann::json cosines = nlohmann::json::array();
    std::vector<int> digit(static_cast<std::size_t>(p_));
    std::vector<int> a(static_cast<std::size_t>(p_));
    std::vector<int> b(static_cast<std::size_t>(p_));
    for (Index n = 0; n < size_; ++n) {
        increment(digit, radix);
        for (int i = 0; i < p_; ++i) {
            const int code = digit[std::size_t(i)];
            a[std::size_t(i)] = code % 2 == 1 ? (code + 1) / 2 : 0;
            b[std::size_t(i)] = code > 0 && code % 2 == 0 ? code / 2 : 0;
        }
        sines.push_back(a);
        cosines.push_back(b);
    }
    return {{"id", kId},
            {"variables", p_},
            {"parameters", {{"degree", degree_}}},
            {"order", "mixed radix over factor codes c_i in 0..2*degree (0: 1, 2j-1: "
                      "sin(2 pi j v_i), 2j: cos(2 pi j v_i)), v_1 the fastest digit"},
            {"sin", std::move(sines)},
            {"cos", std::move(cosines)}};
}

std::unique_ptr<FourierBasis> FourierBasis::load(const nlohmann::json& saved) {
    int p = 0;
    const nlohmann::json params = basis_params::savedParameters(saved, kId, p);
    auto basis = create(p, params);
    const nlohmann::json expected = basis->toJson();
    for (const char* key : {"sin", "cos"}) {
        if (!saved.contains(key) || !saved[key].is_array())
            throw InputError(std::string("saved basis '") + kId + "': field '" + key +
                             "' is missing or not an array");
        if (saved[key] != expected[key])
            throw InputError(std::string("saved basis '") + kId + "': the '" + key +
                             "' multipliers differ from this build's order for p = " +
                             std::to_string(p) + ", degree " + std::to_string(basis->degree()));
    }
    return basis;
}

} // namespace koopman
