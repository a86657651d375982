#pragma once
/// @file LiftedKernel.h
/// @brief The inner product ψ(a)·ψ(b) of two lifted states (METHOD.md §5) in closed form, for
/// a basis that has one: what the kernel route of a fit (docs/kernel-route.md) computes the
/// K x K form of METHOD.md §6 and its predictions from, without forming a single feature.
#include "koopman/Types.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

namespace koopman {

class LiftedKernel {
public:
    virtual ~LiftedKernel() = default;

    /// The id of the basis whose ψ this is the inner product of ("fourier").
    [[nodiscard]] virtual std::string id() const = 0;
    /// p, the number of variables.
    [[nodiscard]] virtual int variables() const = 0;
    /// N_h of the basis (METHOD.md §4), as the basis itself would report it.
    [[nodiscard]] virtual std::uint64_t basisSize() const = 0;
    /// True when ψ leaves the basis's degree-one terms out (as Basis::containsLinearTerms).
    [[nodiscard]] virtual bool containsLinearTerms() const = 0;

    /// Per-sample numbers the kernel is evaluated from (B x preparedColumns() from v, B x p),
    /// so that those of the training points are computed once.
    [[nodiscard]] virtual Index preparedColumns() const = 0;
    virtual void prepare(const Eigen::Ref<const Matrix>& v, Matrix& prepared) const = 0;
    /// out(i, j) = ψ(a_i)·ψ(b_j) from prepare()d rows of a (out's rows) and b (its columns).
    virtual void evaluate(const Eigen::Ref<const Matrix>& preparedA,
                          const Eigen::Ref<const Matrix>& preparedB,
                          Eigen::Ref<Matrix> out) const = 0;
    /// Floating-point operations of one entry of evaluate() (the guard's estimate).
    [[nodiscard]] virtual double flopsPerEntry() const = 0;

    /// {"id", "variables", "parameters"}: what BasisFactory::createKernel rebuilds it from.
    [[nodiscard]] virtual nlohmann::json toJson() const = 0;
};

} // namespace koopman
