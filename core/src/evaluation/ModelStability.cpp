// The stability part of a fit's health (FitHealth.h): which state matrix each model has and
// its spectral radius, and the names of regressor columns.
#include "koopman/evaluation/FitHealth.h"

#include "koopman/models/Blas.h"
#include "koopman/models/KoopmanNonlinearModel.h"
#include "koopman/models/LiftedKoopmanModel.h"
#include "koopman/models/StateSpaceModel.h"
#include "koopman/prep/DelayEmbedding.h"

#include <complex>
#include <string>

namespace koopman {

namespace {

/// Jacobian of the KNM's state map ζ_k ↦ ζ_{k+1} = shift(ζ_k, W ψ([ζ_k; u]), u) at ζ = 0,
/// u = 0, by central differences (the bases are smooth; the step balances truncation, h²,
/// against rounding, ε/h).
Matrix knmJacobianAtOrigin(const KoopmanNonlinearModel& model) {
    const ModelConfig& c = model.config();
    const DelayEmbedding embedding{c.outputs, c.inputs, c.delays};
    const Index q = embedding.dimension();
    const Vector u = Vector::Zero(c.inputs);
    const auto step = [&](const Vector& zeta) {
        Vector v(q + c.inputs);
        v << zeta, u;
        const Vector yNext = model.w() * model.liftedState().liftOne(v);
        return embedding.shift(zeta, yNext, u);
    };
    constexpr double h = 1e-5;
    Matrix jacobian(q, q);
    for (Index i = 0; i < q; ++i) {
        Vector plus = Vector::Zero(q), minus = Vector::Zero(q);
        plus(i) = h;
        minus(i) = -h;
        jacobian.col(i) = (step(plus) - step(minus)) / (2.0 * h);
    }
    return jacobian;
}

std::string lagged(const std::string& channel, Index lag) {
    return channel + (lag == 0 ? "[k]" : "[k-" + std::to_string(lag) + "]");
}

/// Name of basis variable i: ζ = [y_k; …; y_{k−d}; u_{k−1}; …; u_{k−d}], then (KNM) u_k.
std::string variableName(const ModelConfig& c, Index i, const Session& session) {
    const Index n = c.outputs, m = c.inputs, d = c.delays;
    const auto output = [&](Index j) {
        return j < session.outputCount() ? session.outputs[j].name : "y" + std::to_string(j + 1);
    };
    const auto input = [&](Index j) {
        return j < session.inputCount() ? session.inputs[j].name : "u" + std::to_string(j + 1);
    };
    if (i < n * (d + 1))
        return lagged(output(i % n), i / n);
    const Index j = i - n * (d + 1);
    if (j < m * d)
        return lagged(input(j % m), 1 + j / m);
    return lagged(input(j - m * d), 0);
}

/// Name of entry i of ψ(v) = [v; h̃(v); 1].
std::string liftedName(const ModelConfig& c, Index liftedDim, Index i, const Session& session) {
    const DelayEmbedding embedding{c.outputs, c.inputs, c.delays};
    const Index p = embedding.dimension() + (c.model == "nonlinear" ? c.inputs : 0);
    if (i < p)
        return variableName(c, i, session);
    if (i == liftedDim - 1)
        return "1";
    return "column " + std::to_string(i);
}

} // namespace

StabilityHealth stabilityOf(const Matrix& a, const std::string& matrix) {
    StabilityHealth s;
    s.matrix = matrix;
    if (a.rows() == 0) {
        s.spectralRadius = 0.0;
        return s;
    }
    if (a.rows() > kStabilityMaxDimension) {
        s.note = "not computed: the " + std::to_string(a.rows()) + " x " +
                 std::to_string(a.cols()) + " matrix is above " +
                 std::to_string(kStabilityMaxDimension) + " x " +
                 std::to_string(kStabilityMaxDimension);
        return s;
    }
    if (!a.allFinite()) {
        s.note = "not computed: the matrix holds a non-finite value";
        return s;
    }
    Eigen::VectorXcd eigenvalues;
    if (!blas::generalEigenvalues(Matrix(a), eigenvalues)) {
        s.note = "not computed: the eigenvalue iteration did not converge";
        return s;
    }
    double radius = 0.0;
    for (Index i = 0; i < eigenvalues.size(); ++i) {
        const double magnitude = std::abs(eigenvalues(i));
        radius = std::max(radius, magnitude);
        if (magnitude > 1.0 + kUnitCircleTolerance)
            ++s.modesOutside;
    }
    s.spectralRadius = radius;
    return s;
}

std::optional<StabilityHealth> modelStability(const Model& model) {
    if (const auto* lifted = dynamic_cast<const LiftedKoopmanModel*>(&model)) {
        // The last row of A is the constant's, set exactly to e_Nᵀ (METHOD.md §6): its mode is
        // 1 whatever the data, so the radius is taken over the rest, the leading block.
        const Index n = lifted->a().rows() - 1;
        const std::string what = lifted->h().empty() ? "A without the constant's mode"
                                                     : "A (u = 0) without the constant's mode";
        return stabilityOf(lifted->a().topLeftCorner(n, n), what);
    }
    if (const auto* ssm = dynamic_cast<const StateSpaceModel*>(&model))
        return stabilityOf(ssm->system().A, "A");
    if (const auto* knm = dynamic_cast<const KoopmanNonlinearModel*>(&model))
        return stabilityOf(knmJacobianAtOrigin(*knm), "Jacobian of the state map at ζ = 0, u = 0");
    return std::nullopt;
}

std::string regressorColumnName(const ModelConfig& c, Index liftedDim, Index column,
                                const Session& session) {
    if (column < liftedDim || c.model == "nonlinear")
        return liftedName(c, liftedDim, column, session);
    const auto input = [&](Index j) {
        return lagged(
            j < session.inputCount() ? session.inputs[j].name : "u" + std::to_string(j + 1), 0);
    };
    Index j = column - liftedDim;
    if (c.model == "bilinear") {
        const Index block = liftedDim - 1; // z̄: z without its constant
        if (j < c.inputs * block)
            return input(j / block) + "·" + liftedName(c, liftedDim, j % block, session);
        j -= c.inputs * block;
    }
    return input(j);
}

} // namespace koopman
