#pragma once
// The small lifted model the control tests plan with (header-only test support).
#include "koopman/control/KoopmanMpc.h"

#include <Eigen/Dense>

#include <cmath>
#include <random>

namespace kwtest {

/// A stable lifted model with n = 2, m = 2, d = 1 (q = n(d+1) + m·d = 6) and a lifting that
/// is not the identity (ψ(ζ) = [ζ; tanh ζ₁; 1], N = 8); its A and B drawn from `seed`.
inline koopman::LiftedPredictor testPredictor(unsigned seed) {
    using koopman::Index;
    using koopman::Matrix;
    using koopman::Vector;
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    const Index N = 8, n = 2, m = 2;
    koopman::LiftedPredictor p;
    p.a = Matrix::NullaryExpr(N, N, [&] { return uni(gen); });
    p.a *= 0.9 / p.a.eigenvalues().cwiseAbs().maxCoeff();
    p.b = Matrix::NullaryExpr(N, m, [&] { return uni(gen); });
    p.c = Matrix::Zero(n, N);
    p.c.leftCols(n) = Matrix::Identity(n, n);
    p.embedding = {2, 2, 1};
    p.lift = [](const Vector& zeta) {
        Vector z(8);
        z.head(6) = zeta;
        z(6) = std::tanh(zeta(0));
        z(7) = 1.0;
        return z;
    };
    return p;
}

} // namespace kwtest
