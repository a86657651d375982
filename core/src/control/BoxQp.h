#pragma once
/// @file BoxQp.h
/// @brief min ½ xᵀ H x + gᵀ x subject to lo ≤ x ≤ hi, by ALGLIB's minqp. Private to the
/// control library so that no ALGLIB header reaches a user of the core.
#include "koopman/Types.h"
#include "koopman/control/KoopmanMpc.h"

#include <memory>
#include <string>

namespace koopman {

class BoxQp {
public:
    struct Result {
        Vector x;
        bool ok = false;
        int termination = 0; ///< ALGLIB's terminationtype (> 0: converged)
        std::string failure; ///< why not, when !ok
    };

    /// H (symmetric positive definite) and the bounds are set once: the solver state keeps
    /// them, and each solve only replaces the linear term and the starting point.
    BoxQp(const Matrix& h, const Vector& lo, const Vector& hi, QpAlgorithm algorithm);
    ~BoxQp();
    BoxQp(const BoxQp&) = delete;
    BoxQp& operator=(const BoxQp&) = delete;

    /// Replaces H (a KBM's controller forms it again every sample).
    void setHessian(const Matrix& h);
    [[nodiscard]] Result solve(const Vector& g, const Vector& start);

private:
    struct State;
    std::unique_ptr<State> state_;
    Index n_ = 0;
};

} // namespace koopman
