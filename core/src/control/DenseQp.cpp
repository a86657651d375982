#include "DenseQp.h"

#include <optimization.h>

#include <algorithm>
#include <cmath>

namespace koopman {

struct DenseQp::State {
    alglib::minqpstate qp;
    alglib::real_1d_array linear;
    alglib::real_1d_array start;
    alglib::real_1d_array x;
    alglib::minqpreport report;
};

namespace {

void copy(const Vector& from, alglib::real_1d_array& to) {
    to.setlength(from.size());
    std::copy(from.data(), from.data() + from.size(), to.getcontent());
}

} // namespace

DenseQp::DenseQp(const Matrix& h, const Vector& lo, const Vector& hi, QpAlgorithm algorithm,
                 bool linearConstraints)
    : state_(std::make_unique<State>()), n_(h.rows()) {
    if (linearConstraints && algorithm == QpAlgorithm::QuickQp)
        algorithm = QpAlgorithm::DenseIpm;
    alglib::minqpcreate(n_, state_->qp);
    setHessian(h);
    alglib::real_1d_array lower, upper;
    copy(lo, lower);
    copy(hi, upper);
    alglib::minqpsetbc(state_->qp, lower, upper);
    // Scaled inputs live in [-1, 1]: unit variable scales are the right ones.
    alglib::minqpsetscaleautodiag(state_->qp);
    // Stopping tolerances: 1e-12 on the step keeps the plan far inside the 1e-8 the closed-form
    // tests ask for, at a cost that docs/control.md measures.
    switch (algorithm) {
    case QpAlgorithm::QuickQp:
        alglib::minqpsetalgoquickqp(state_->qp, 0.0, 0.0, 1e-12, 0, true);
        break;
    case QpAlgorithm::Bleic:
        alglib::minqpsetalgobleic(state_->qp, 0.0, 0.0, 1e-12, 0);
        break;
    case QpAlgorithm::DenseAul:
        alglib::minqpsetalgodenseaul(state_->qp, 1e-12, 1e4, 0);
        break;
    case QpAlgorithm::DenseIpm:
        alglib::minqpsetalgodenseipm(state_->qp, 1e-12);
        break;
    }
    state_->linear.setlength(n_);
    state_->start.setlength(n_);
}

DenseQp::~DenseQp() = default;

void DenseQp::setHessian(const Matrix& h) {
    alglib::real_2d_array quadratic;
    quadratic.setlength(n_, n_);
    for (Index i = 0; i < n_; ++i)
        for (Index j = 0; j < n_; ++j)
            quadratic[i][j] = h(i, j);
    alglib::minqpsetquadraticterm(state_->qp, quadratic, true);
}

void DenseQp::setLinearConstraints(const Matrix& c, const Vector& cl, const Vector& cu) {
    alglib::real_2d_array rows;
    rows.setlength(c.rows(), c.cols());
    for (Index i = 0; i < c.rows(); ++i)
        for (Index j = 0; j < c.cols(); ++j)
            rows[i][j] = c(i, j);
    alglib::real_1d_array lower, upper;
    // ALGLIB takes an infinite bound as its own ±infinity (fp_neginf / fp_posinf).
    lower.setlength(cl.size());
    upper.setlength(cu.size());
    for (Index i = 0; i < cl.size(); ++i) {
        lower[i] = std::isfinite(cl(i)) ? cl(i) : alglib::fp_neginf;
        upper[i] = std::isfinite(cu(i)) ? cu(i) : alglib::fp_posinf;
    }
    alglib::minqpsetlc2dense(state_->qp, rows, lower, upper, c.rows());
}

DenseQp::Result DenseQp::solve(const Vector& g, const Vector& start) {
    Result result;
    try {
        copy(g, state_->linear);
        copy(start, state_->start);
        alglib::minqpsetlinearterm(state_->qp, state_->linear);
        alglib::minqpsetstartingpoint(state_->qp, state_->start);
        alglib::minqpoptimize(state_->qp);
        alglib::minqpresults(state_->qp, state_->x, state_->report);
    } catch (const alglib::ap_error& e) {
        result.failure = "ALGLIB minqp: " + e.msg;
        return result;
    }
    result.termination = static_cast<int>(state_->report.terminationtype);
    if (result.termination <= 0) {
        result.failure =
            "ALGLIB minqp stopped with terminationtype " + std::to_string(result.termination);
        return result;
    }
    result.x = Eigen::Map<const Vector>(state_->x.getcontent(), n_);
    if (!result.x.allFinite()) {
        result.failure = "ALGLIB minqp returned a non-finite plan";
        return result;
    }
    result.ok = true;
    return result;
}

} // namespace koopman
