#include "koopman/lifting/FourierKernel.h"

#include "koopman/Error.h"
#include "koopman/lifting/BasisParameters.h"
#include "koopman/lifting/Dimensions.h"
#include "koopman/lifting/FourierBasis.h"
#include "koopman/lifting/TrigTables.h"

#include <algorithm>
#include <string>

namespace koopman {

namespace {

/// Output tile side: a tile and its per-variable factor stay in the cache while the p factors
/// are multiplied in.
constexpr Index kTile = 256;

} // namespace

FourierKernel::FourierKernel(int p, int degree) : p_(p), degree_(degree) {
    basis_params::checkVariables(p, FourierBasis::kId);
    if (degree < 1 || degree > FourierBasis::kMaxDegree)
        throw InputError(std::string("basis '") + FourierBasis::kId + "': parameter 'degree' " +
                         "must be in [1, " + std::to_string(FourierBasis::kMaxDegree) + "], got " +
                         std::to_string(degree));
}

std::string FourierKernel::id() const {
    return FourierBasis::kId;
}

std::uint64_t FourierKernel::basisSize() const {
    return dims::fourier(p_, degree_);
}

Index FourierKernel::preparedColumns() const {
    return Index(p_) * (1 + 2 * degree_);
}

void FourierKernel::prepare(const Eigen::Ref<const Matrix>& v, Matrix& prepared) const {
    if (v.cols() != p_)
        throw InputError(std::string("kernel of basis '") + FourierBasis::kId + "': needs " +
                         std::to_string(p_) + " variables, got " + std::to_string(v.cols()));
    Matrix tables;
    trig::fill(v, degree_, tables);
    prepared.resize(v.rows(), preparedColumns());
    prepared.leftCols(p_) = v;
    prepared.rightCols(tables.cols()) = tables;
}

void FourierKernel::evaluate(const Eigen::Ref<const Matrix>& a, const Eigen::Ref<const Matrix>& b,
                             Eigen::Ref<Matrix> out) const {
    const Index columns = preparedColumns();
    if (a.cols() != columns || b.cols() != columns || out.rows() != a.rows() ||
        out.cols() != b.rows())
        throw InputError(std::string("kernel of basis '") + FourierBasis::kId +
                         "': evaluate needs prepared rows of " + std::to_string(columns) +
                         " columns and an output of " + std::to_string(a.rows()) + " x " +
                         std::to_string(b.rows()));
    const Index width = 2 * degree_; // variable i's sin/cos columns: p + i·2ρ …
    Matrix product;
    Matrix factor;
    for (Index c0 = 0; c0 < b.rows(); c0 += kTile) {
        const Index nc = std::min(kTile, b.rows() - c0);
        for (Index r0 = 0; r0 < a.rows(); r0 += kTile) {
            const Index nr = std::min(kTile, a.rows() - r0);
            const auto ra = a.middleRows(r0, nr);
            const auto rb = b.middleRows(c0, nc);
            product.setOnes(nr, nc);
            for (int i = 0; i < p_; ++i) {
                const Index first = p_ + Index(i) * width;
                factor.noalias() =
                    ra.middleCols(first, width) * rb.middleCols(first, width).transpose();
                product.array() *= factor.array() + 1.0;
            }
            auto tile = out.block(r0, c0, nr, nc);
            tile.noalias() = ra.leftCols(p_) * rb.leftCols(p_).transpose();
            tile += product;
        }
    }
}

double FourierKernel::flopsPerEntry() const {
    return double(p_) * (4.0 * degree_ + 4.0);
}

nlohmann::json FourierKernel::toJson() const {
    return {{"id", FourierBasis::kId}, {"variables", p_}, {"parameters", {{"degree", degree_}}}};
}

} // namespace koopman
