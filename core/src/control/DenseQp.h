#pragma once
/// @file DenseQp.h
/// @brief min ½ xᵀ H x + bᵀ x subject to lo ≤ x ≤ hi and, optionally, two-sided linear
/// constraints cl ≤ C x ≤ cu, by ALGLIB's minqp. Private to the control library so that no
/// ALGLIB header reaches a user of the core.
#include "koopman/Types.h"
#include "koopman/control/KoopmanMpc.h"

#include <memory>
#include <string>

namespace koopman {

class DenseQp {
public:
    struct Result {
        Vector x;
        bool ok = false;
        int termination = 0; ///< ALGLIB's terminationtype (> 0: converged)
        std::string failure; ///< why not, when !ok
    };

    /// H (symmetric positive definite) and the bounds are set once: the solver state keeps
    /// them, and each solve only replaces the linear term and the starting point. QuickQP
    /// takes box constraints only: with `linearConstraints` the dense interior point is used
    /// in its place (docs/control.md "Output bounds").
    DenseQp(const Matrix& h, const Vector& lo, const Vector& hi, QpAlgorithm algorithm,
            bool linearConstraints = false);
    ~DenseQp();
    DenseQp(const DenseQp&) = delete;
    DenseQp& operator=(const DenseQp&) = delete;

    /// Replaces H (a KBM's controller forms it again every sample).
    void setHessian(const Matrix& h);
    /// Replaces the linear constraints cl ≤ C x ≤ cu (±infinity for a one-sided row); only
    /// for a solver made with `linearConstraints`.
    void setLinearConstraints(const Matrix& c, const Vector& cl, const Vector& cu);
    [[nodiscard]] Result solve(const Vector& b, const Vector& start);

private:
    struct State;
    std::unique_ptr<State> state_;
    Index n_ = 0;
};

} // namespace koopman
