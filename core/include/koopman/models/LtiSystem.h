#pragma once
/// @file LtiSystem.h
/// @brief The discrete LTI system that N4SID identifies and the state-space baseline
/// simulates, in a header of its own so that neither N4sid.h nor StateSpaceModel.h needs the
/// other for it. (simulate/advance are defined in StateSpaceModel.cpp beside the stepper the
/// model's rollouts share.)
#include "koopman/Types.h"

namespace koopman {

/// @brief x_{k+1} = A x_k + B u_k, y_k = C x_k + D u_k (deviation variables: means removed).
struct LtiSystem {
    Matrix A; ///< n_x x n_x
    Matrix B; ///< n_x x m
    Matrix C; ///< n x n_x
    Matrix D; ///< n x m

    [[nodiscard]] Index order() const { return A.rows(); }
    [[nodiscard]] Index inputs() const { return B.cols(); }
    [[nodiscard]] Index outputs() const { return C.rows(); }

    /// Outputs (rows of u) of the system started at x0 and driven by u (K x m).
    [[nodiscard]] Matrix simulate(const Vector& x0, const Matrix& u) const;
    /// The state after feeding rows [0, steps) of u from x0 (x_{steps}).
    [[nodiscard]] Vector advance(const Vector& x0, const Matrix& u, Index steps) const;
};

} // namespace koopman
