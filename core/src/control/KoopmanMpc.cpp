#include "koopman/control/KoopmanMpc.h"

#include "DenseQp.h"

#include "koopman/Error.h"
#include "koopman/evaluation/SavedModel.h"
#include "koopman/models/LiftedKoopmanModel.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

namespace koopman {

LiftedPredictor liftedPredictorOf(const SavedModel& saved) {
    const std::string& id = saved.modelId;
    const auto* lifted = dynamic_cast<const LiftedKoopmanModel*>(saved.model.get());
    if (id == "nonlinear")
        throw RefusedError("model '" + id +
                           "': Koopman MPC needs a Koopman linear or bilinear "
                           "model; a nonlinear model is nonlinear in u (refit it as a linear "
                           "model)");
    if (id != "linear" && id != "bilinear")
        throw RefusedError("model '" + id +
                           "': Koopman MPC needs a Koopman linear or bilinear model");
    if (!lifted)
        throw RefusedError("model '" + id +
                           "' was fitted on the kernel route and keeps no "
                           "explicit A and B: Koopman MPC needs them (refit with a smaller "
                           "basis)");
    if (!lifted->fitted())
        throw RefusedError("model '" + id + "' is not fitted");
    LiftedPredictor p;
    p.a = lifted->a();
    p.b = lifted->b();
    p.c = lifted->c();
    if (id == "bilinear")
        p.h = lifted->h();
    p.embedding = lifted->embedding();
    // The model's own ψ (a copy of its shared basis), so the controller lifts exactly as the
    // model was fitted.
    const LiftedState lifting = lifted->liftedState();
    p.lift = [lifting](const Vector& zeta) { return lifting.liftOne(zeta); };
    return p;
}

Vector LiftedPredictor::step(const Vector& z, const Vector& u) const {
    Vector next = a * z + b * u;
    for (std::size_t i = 0; i < h.size(); ++i)
        next += u(static_cast<Index>(i)) * (h[i] * z);
    return next;
}

const char* toString(QpAlgorithm algorithm) {
    switch (algorithm) {
    case QpAlgorithm::QuickQp:
        return "quickqp";
    case QpAlgorithm::Bleic:
        return "bleic";
    case QpAlgorithm::DenseAul:
        return "dense-aul";
    case QpAlgorithm::DenseIpm:
        return "dense-ipm";
    }
    return "?";
}

QpAlgorithm qpAlgorithmFromString(const std::string& name) {
    for (QpAlgorithm a :
         {QpAlgorithm::QuickQp, QpAlgorithm::Bleic, QpAlgorithm::DenseAul, QpAlgorithm::DenseIpm})
        if (name == toString(a))
            return a;
    throw InputError("unknown QP algorithm '" + name +
                     "' (known: quickqp, bleic, dense-aul, dense-ipm)");
}

MpcSettings defaultMpcSettings(int outputs, int inputs, double q, double r, double s) {
    MpcSettings settings;
    settings.q = Vector::Constant(outputs, q);
    settings.r = Vector::Constant(inputs, r);
    settings.s = Vector::Constant(inputs, s);
    settings.uMin = Vector::Constant(inputs, -1.0);
    settings.uMax = Vector::Constant(inputs, 1.0);
    return settings;
}

namespace {

void checkWeights(const char* name, const Vector& w, Index size) {
    if (w.size() != size)
        throw InputError(std::string("MPC weight ") + name + ": " + std::to_string(w.size()) +
                         " values for " + std::to_string(size) + " channels");
    if (!w.allFinite() || (w.array() < 0.0).any())
        throw InputError(std::string("MPC weight ") + name + " must be finite and >= 0");
}

void check(const LiftedPredictor& p, const MpcSettings& s) {
    const Index n = p.c.rows(), m = p.b.cols(), N = p.a.rows();
    if (p.a.cols() != N || p.b.rows() != N || p.c.cols() != N || n < 1 || m < 1)
        throw InputError("MPC: the predictor's A, B and C do not agree in shape");
    if (!p.h.empty() && static_cast<Index>(p.h.size()) != m)
        throw InputError("MPC: a bilinear predictor needs one H_i per input");
    for (const Matrix& hi : p.h)
        if (hi.rows() != N || hi.cols() != N)
            throw InputError("MPC: the bilinear predictor's H_i are not N x N");
    if (p.embedding.outputs != n || p.embedding.inputs != m || !p.lift)
        throw InputError("MPC: the predictor's delay embedding does not match C and B");
    if (s.horizon < 1 || s.horizon > 1000)
        throw InputError("MPC horizon must be 1..1000 samples (got " + std::to_string(s.horizon) +
                         ")");
    checkWeights("Q", s.q, n);
    checkWeights("R", s.r, m);
    checkWeights("S", s.s, m);
    if (s.uMin.size() != m || s.uMax.size() != m)
        throw InputError("MPC input bounds: " + std::to_string(m) + " values needed");
    for (Index i = 0; i < m; ++i)
        if (!(s.uMin(i) <= s.uMax(i)))
            throw InputError("MPC input bounds of input " + std::to_string(i + 1) +
                             ": min is above max");
    if (!(s.budgetSeconds > 0.0))
        throw InputError("MPC time budget must be > 0 s");
    if (s.yMin.size() == 0 && s.yMax.size() == 0)
        return;
    if (s.yMin.size() != n || s.yMax.size() != n)
        throw InputError("MPC output bounds: " + std::to_string(n) + " values each needed");
    for (Index j = 0; j < n; ++j)
        if (std::isnan(s.yMin(j)) || std::isnan(s.yMax(j)) || !(s.yMin(j) <= s.yMax(j)))
            throw InputError("MPC output bounds of output " + std::to_string(j + 1) +
                             ": min is above max");
    if (!(s.boundWeight > 0.0) || !std::isfinite(s.boundWeight))
        throw InputError("MPC output-bound weight must be finite and > 0");
}

} // namespace

KoopmanMpc::KoopmanMpc(LiftedPredictor predictor, MpcSettings settings)
    : predictor_(std::move(predictor)), settings_(std::move(settings)) {
    check(predictor_, settings_);
    const Matrix& a = predictor_.a;
    const Matrix& b = predictor_.b;
    const Matrix& c = predictor_.c;
    const Index n = c.rows(), m = b.cols(), N = a.rows(), np = settings_.horizon;

    // F = [CA; CA²; …; CA^Np], G(i, j) = C A^{i−j} B for j ≤ i (1-based blocks): the powers
    // C A^k are built once, by repeated multiplication from the left of C.
    std::vector<Matrix> cPowers; // C A^k, k = 0 … Np
    cPowers.push_back(c);
    for (Index k = 1; k <= np; ++k)
        cPowers.push_back(cPowers.back() * a);
    f_.resize(np * n, N);
    g_ = Matrix::Zero(np * n, np * m);
    for (Index i = 0; i < np; ++i) {
        f_.middleRows(i * n, n) = cPowers[i + 1];
        for (Index j = 0; j <= i; ++j)
            g_.block(i * n, j * m, n, m) = cPowers[i - j] * b;
    }

    // D the first difference (Δu_i = u_i − u_{i−1}, u_{−1} in e).
    // (For a KBM these are its linearization at the origin, until the first sample's.)
    d_ = Matrix::Identity(np * m, np * m);
    for (Index i = 1; i < np; ++i)
        d_.block(i * m, (i - 1) * m, m, m) = -Matrix::Identity(m, m);
    formHessian();

    // The cost is Uᵀ H U + 2 gᵀ U; minqp minimizes ½ xᵀ A x + bᵀ x, the same minimizer with
    // A = H and b = g.
    qp_ = std::make_unique<DenseQp>(qpHessian(), qpLowerBound(), qpUpperBound(),
                                    settings_.algorithm, hasOutputBounds());
}

KoopmanMpc::~KoopmanMpc() = default;

void KoopmanMpc::formHessian() {
    const Index np = settings_.horizon;
    // Q̄, R̄, S̄ block diagonal.
    const Vector qBar = settings_.q.replicate(np, 1);
    const Vector rBar = settings_.r.replicate(np, 1);
    const Vector sBar = settings_.s.replicate(np, 1);
    gq_ = g_.transpose() * qBar.asDiagonal();
    h_ = gq_ * g_;
    h_.diagonal() += rBar;
    h_ += d_.transpose() * sBar.asDiagonal() * d_;
    h_ = 0.5 * (h_ + h_.transpose()); // exactly symmetric, as the solver reads one triangle
}

void KoopmanMpc::linearize(const Vector& z, const Vector& nominal) {
    const LiftedPredictor& p = predictor_;
    if (!p.bilinear())
        throw InputError("MPC: linearize() is for a bilinear predictor");
    const Index n = p.c.rows(), m = p.b.cols(), N = p.a.rows(), np = settings_.horizon;
    if (z.size() != N || nominal.size() != np * m)
        throw InputError("MPC: the lifted state or the nominal plan has the wrong size");
    // The nominal rollout z̄_{j+1} = A z̄_j + Σ_i ū_{j,i} H_i z̄_j + B ū_j, and its Jacobians
    // A_j = ∂z̄_{j+1}/∂z̄_j, B_j = ∂z̄_{j+1}/∂ū_j.
    std::vector<Matrix> aj(static_cast<std::size_t>(np)), bj(static_cast<std::size_t>(np));
    Vector zBar = z;
    Vector yBar(np * n);
    for (Index j = 0; j < np; ++j) {
        const Vector uj = nominal.segment(j * m, m);
        Matrix& a = aj[std::size_t(j)];
        Matrix& b = bj[std::size_t(j)];
        a = p.a;
        b = p.b;
        for (Index i = 0; i < m; ++i) {
            a += uj(i) * p.h[std::size_t(i)];
            b.col(i) += p.h[std::size_t(i)] * zBar;
        }
        zBar = a * zBar + p.b * uj; // = A z̄ + Σ ū_i H_i z̄ + B ū
        yBar.segment(j * n, n) = p.c * zBar;
    }
    // G(i, j) = C A_{i−1} ⋯ A_{j+1} B_j for j < i (0-based: row block i holds ŷ_{k+i+1}).
    g_ = Matrix::Zero(np * n, np * m);
    for (Index j = 0; j < np; ++j) {
        Matrix carried = bj[std::size_t(j)];
        for (Index i = j; i < np; ++i) {
            g_.block(i * n, j * m, n, m) = p.c * carried;
            if (i + 1 < np)
                carried = aj[std::size_t(i + 1)] * carried;
        }
    }
    offset_ = yBar - g_ * nominal;
    formHessian();
}

void KoopmanMpc::restart() {
    plan_.resize(0);
}

Vector KoopmanMpc::relift(const Matrix& y, const Matrix& u, Index k) const {
    return predictor_.lift(predictor_.embedding.at(y, u, k));
}

Vector KoopmanMpc::linearTerm(const Vector& z, const Matrix& preview,
                              const Vector& previousInput) const {
    const Index n = predictor_.c.rows(), m = predictor_.b.cols(), np = settings_.horizon;
    if (preview.rows() != np || preview.cols() != n)
        throw InputError("MPC: the reference preview must be " + std::to_string(np) + " x " +
                         std::to_string(n));
    if (z.size() != predictor_.a.rows() || previousInput.size() != m)
        throw InputError("MPC: the lifted state or the last input has the wrong size");
    Vector error = predictor_.bilinear() ? offset_ : Vector(f_ * z);
    if (error.size() != np * n)
        throw InputError("MPC: a bilinear predictor plans only after linearize()");
    for (Index i = 0; i < np; ++i)
        error.segment(i * n, n) -= preview.row(i).transpose();
    Vector g = gq_ * error;
    // −DᵀS̄e: e = [u_{k−1}; 0; …] reaches only the first block of Dᵀ (the identity).
    g.head(m) -= settings_.s.cwiseProduct(previousInput);
    return g;
}

MpcDecision KoopmanMpc::decide(const Vector& z, const Matrix& preview,
                               const Vector& previousInput) {
    const Index m = predictor_.b.cols(), np = settings_.horizon;
    // The shifted previous plan: what a late solve falls back on and where a solve starts.
    Vector shifted(np * m);
    if (plan_.size() != np * m) {
        for (Index i = 0; i < np; ++i)
            shifted.segment(i * m, m) = previousInput;
    } else {
        shifted.head((np - 1) * m) = plan_.tail((np - 1) * m);
        shifted.tail(m) = plan_.tail(m);
    }
    // The bounds of U only: with output bounds the QP's variables end in the slacks.
    shifted = shifted.cwiseMax(qpLowerBound().head(np * m))
                  .cwiseMin(qpUpperBound().head(np * m));

    const auto started = std::chrono::steady_clock::now();
    if (predictor_.bilinear()) {
        // One SQP step: the model linearized along the shifted plan, the QP formed again.
        linearize(z, shifted);
        qp_->setHessian(qpHessian());
    }
    const Index slacks = slackCount();
    Vector b(np * m + slacks), start(np * m + slacks);
    b.head(np * m) = linearTerm(z, preview, previousInput);
    start.head(np * m) = shifted;
    if (slacks > 0) {
        setOutputBoundRows(predictor_.bilinear() ? offset_ : Vector(f_ * z));
        b.tail(slacks).setConstant(settings_.boundWeight); // the exact (L1) part of ρ(ε + ½ε²)
        start.tail(slacks).setZero();
    }
    DenseQp::Result solved = qp_->solve(b, start);
    const auto stopped = std::chrono::steady_clock::now();

    MpcDecision decision;
    decision.solveSeconds = std::chrono::duration<double>(stopped - started).count();
    if (!solved.ok) {
        decision.late = true;
        decision.failure = solved.failure;
    } else if (decision.solveSeconds > settings_.budgetSeconds) {
        decision.late = true;
        decision.failure = "the solve took longer than its budget";
    }
    decision.plan = decision.late ? shifted : Vector(solved.x.head(np * m));
    if (!decision.late && slacks > 0)
        decision.boundSlack = std::max(0.0, solved.x.tail(slacks).maxCoeff());
    decision.u = decision.plan.head(m);
    plan_ = decision.plan;
    return decision;
}

Index KoopmanMpc::slackCount() const {
    return hasOutputBounds() ? predictor_.c.rows() : 0;
}

Vector KoopmanMpc::qpLowerBound() const {
    Vector lo(settings_.horizon * predictor_.b.cols() + slackCount());
    lo << settings_.uMin.replicate(settings_.horizon, 1), Vector::Zero(slackCount());
    return lo;
}

Vector KoopmanMpc::qpUpperBound() const {
    Vector hi(settings_.horizon * predictor_.b.cols() + slackCount());
    hi << settings_.uMax.replicate(settings_.horizon, 1),
        Vector::Constant(slackCount(), std::numeric_limits<double>::infinity());
    return hi;
}

Matrix KoopmanMpc::qpHessian() const {
    const Index slacks = slackCount();
    if (slacks == 0)
        return h_;
    const Index u = h_.rows();
    Matrix full = Matrix::Zero(u + slacks, u + slacks);
    full.topLeftCorner(u, u) = h_;
    full.bottomRightCorner(slacks, slacks).diagonal().setConstant(settings_.boundWeight);
    return full;
}

void KoopmanMpc::setOutputBoundRows(const Vector& free) {
    const Index n = predictor_.c.rows(), np = settings_.horizon, u = g_.cols();
    const double inf = std::numeric_limits<double>::infinity();
    // Two rows per predicted output, one per side: G_row U − ε_j ≤ yMax_j − free and
    // G_row U + ε_j ≥ yMin_j − free. A side without a bound keeps its row, open (±inf), so
    // the constraint matrix has the same shape every sample.
    Matrix c = Matrix::Zero(2 * np * n, u + n);
    Vector lo(2 * np * n), hi(2 * np * n);
    for (Index i = 0; i < np; ++i)
        for (Index j = 0; j < n; ++j) {
            const Index row = i * n + j, upper = 2 * row, lower = 2 * row + 1;
            c.row(upper).head(u) = g_.row(row);
            c(upper, u + j) = -1.0;
            lo(upper) = -inf;
            hi(upper) = std::isfinite(settings_.yMax(j)) ? settings_.yMax(j) - free(row) : inf;
            c.row(lower).head(u) = g_.row(row);
            c(lower, u + j) = 1.0;
            lo(lower) = std::isfinite(settings_.yMin(j)) ? settings_.yMin(j) - free(row) : -inf;
            hi(lower) = inf;
        }
    qp_->setLinearConstraints(c, lo, hi);
}

} // namespace koopman
