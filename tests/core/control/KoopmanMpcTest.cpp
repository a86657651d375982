// Koopman MPC (METHOD.md §10) against closed forms computed here, independently of the
// controller: the condensed F and G against a direct rollout of the model, the plan with
// inactive bounds against −H⁻¹g (Hessian and linear term assembled here term by term from the
// cost, solved by Eigen's LDLT), the KKT conditions with active bounds, a scalar model's
// first move derived by hand, the late-solve fallback, the KBM's SQP linearization against
// its rollout and finite differences, and the refusal of other models.
#include "TestPredictor.h"
#include "TestSupport.h"

#include "koopman/Error.h"
#include "koopman/control/KoopmanMpc.h"
#include "koopman/evaluation/SavedModel.h"

#include <Eigen/Dense>
#include <QtTest>

#include <limits>

#include <random>

using koopman::Index;
using koopman::Matrix;
using koopman::Vector;

namespace {

using kwtest::testPredictor;

koopman::MpcSettings settings(int horizon, double bound) {
    koopman::MpcSettings s = koopman::defaultMpcSettings(2, 2, 1.5, 0.02, 0.7);
    s.horizon = horizon;
    s.uMin = Vector::Constant(2, -bound);
    s.uMax = Vector::Constant(2, bound);
    s.budgetSeconds = 10.0; // timing is not what these tests are about
    return s;
}

/// The cost's Hessian and linear term assembled from its definition, sample by sample:
/// J(U) = Σ_i (ŷ_i − r_i)ᵀQ(ŷ_i − r_i) + u_{i−1}ᵀR u_{i−1} + Δu_{i−1}ᵀS Δu_{i−1}, with ŷ_i
/// from the rollout (affine in U: ŷ_i = P_i z + Σ_j M_ij u_j). J = UᵀHU + 2gᵀU + c.
void costTerms(const koopman::LiftedPredictor& p, const koopman::MpcSettings& s, const Vector& z,
               const Matrix& preview, const Vector& uPrev, Matrix& h, Vector& g) {
    const Index n = p.c.rows(), m = p.b.cols(), np = s.horizon;
    h = Matrix::Zero(np * m, np * m);
    g = Vector::Zero(np * m);
    for (Index i = 1; i <= np; ++i) {
        // ŷ_i = C A^i z + Σ_{j<i} C A^{i−1−j} B u_j: the row block of U it depends on.
        Matrix rowBlock = Matrix::Zero(n, np * m);
        Matrix power = Matrix::Identity(p.a.rows(), p.a.cols());
        for (Index j = i - 1; j >= 0; --j) {
            rowBlock.middleCols(j * m, m) = p.c * power * p.b;
            power = p.a * power;
        }
        const Vector free = p.c * power * z - preview.row(i - 1).transpose(); // power = A^i
        const Matrix q = s.q.asDiagonal();
        h += rowBlock.transpose() * q * rowBlock;
        g += rowBlock.transpose() * q * free;
    }
    for (Index i = 0; i < np; ++i) {
        h.block(i * m, i * m, m, m) += Matrix(s.r.asDiagonal());
        // Δu_i = u_i − u_{i−1}: selector rows for u_i and u_{i−1} (u_{−1} is a constant).
        Matrix delta = Matrix::Zero(m, np * m);
        delta.middleCols(i * m, m) = Matrix::Identity(m, m);
        Vector constant = Vector::Zero(m);
        if (i > 0)
            delta.middleCols((i - 1) * m, m) = -Matrix::Identity(m, m);
        else
            constant = -uPrev;
        h += delta.transpose() * s.s.asDiagonal() * delta;
        g += delta.transpose() * s.s.asDiagonal() * constant;
    }
}

/// D: Δu_i = u_i − u_{i−1} for m = 2 inputs over `horizon` samples (u_{−1} left out).
Matrix difference(int horizon) {
    Matrix d = Matrix::Identity(horizon * 2, horizon * 2);
    for (int i = 1; i < horizon; ++i)
        d.block(i * 2, (i - 1) * 2, 2, 2) = -Matrix::Identity(2, 2);
    return d;
}

Matrix randomPreview(int horizon, unsigned seed) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> uni(-0.8, 0.8);
    return Matrix::NullaryExpr(horizon, 2, [&] { return uni(gen); });
}

} // namespace

class KoopmanMpcTest : public QObject {
    Q_OBJECT

private slots:
    void condensedPredictionMatchesRollout() {
        const koopman::LiftedPredictor p = testPredictor(1);
        koopman::KoopmanMpc mpc(p, settings(7, 1.0));
        std::mt19937 gen(2);
        std::uniform_real_distribution<double> uni(-1.0, 1.0);
        const Vector z = Vector::NullaryExpr(8, [&] { return uni(gen); });
        const Vector u = Vector::NullaryExpr(14, [&] { return uni(gen); });
        const Vector predicted = mpc.f() * z + mpc.g() * u;
        Vector state = z;
        for (Index i = 0; i < 7; ++i) {
            state = p.a * state + p.b * u.segment(i * 2, 2);
            const Vector y = p.c * state;
            for (Index j = 0; j < 2; ++j)
                KW_EXPECT_NEAR(predicted(i * 2 + j), y(j), 1e-12);
        }
    }

    void inactiveBoundsGiveTheUnconstrainedMinimizer_data() {
        QTest::addColumn<QString>("algorithm");
        QTest::addColumn<double>("tol");
        QTest::newRow("quickqp") << "quickqp" << 1e-8;
        QTest::newRow("dense-aul") << "dense-aul" << 1e-8;
        QTest::newRow("dense-ipm") << "dense-ipm" << 1e-8;
        // BLEIC stops short of 1e-8 whatever its tolerances (measured: 6e-8 here), one reason
        // it is not the default (docs/control.md).
        QTest::newRow("bleic") << "bleic" << 1e-6;
    }
    void inactiveBoundsGiveTheUnconstrainedMinimizer() {
        QFETCH(QString, algorithm);
        QFETCH(double, tol);
        const koopman::LiftedPredictor p = testPredictor(3);
        koopman::MpcSettings s = settings(10, 1e6);
        s.algorithm = koopman::qpAlgorithmFromString(algorithm.toStdString());
        koopman::KoopmanMpc mpc(p, s);
        const Vector z = Vector::LinSpaced(8, -0.5, 0.6);
        const Matrix preview = randomPreview(10, 4);
        const Vector uPrev = (Vector(2) << 0.3, -0.2).finished();
        Matrix h;
        Vector g;
        costTerms(p, s, z, preview, uPrev, h, g);
        const Vector expected = -h.ldlt().solve(g);
        QVERIFY(expected.cwiseAbs().maxCoeff() < 1e5); // the bounds are inactive indeed
        const koopman::MpcDecision decision = mpc.decide(z, preview, uPrev);
        QVERIFY2(!decision.late, decision.failure.c_str());
        QCOMPARE(decision.plan.size(), expected.size());
        for (Index i = 0; i < expected.size(); ++i)
            KW_EXPECT_NEAR(decision.plan(i), expected(i), tol);
        KW_EXPECT_NEAR(decision.u(0), expected(0), tol);
        KW_EXPECT_NEAR(decision.u(1), expected(1), tol);
        // The controller's own Hessian is the one assembled here.
        QVERIFY((mpc.hessian() - h).cwiseAbs().maxCoeff() < 1e-10 * h.cwiseAbs().maxCoeff());
    }

    void activeBoundsSatisfyKkt_data() {
        QTest::addColumn<QString>("algorithm");
        for (const char* a : {"quickqp", "bleic", "dense-aul", "dense-ipm"})
            QTest::newRow(a) << QString::fromLatin1(a);
    }
    void activeBoundsSatisfyKkt() {
        QFETCH(QString, algorithm);
        const koopman::LiftedPredictor p = testPredictor(5);
        koopman::MpcSettings s = settings(10, 0.05);
        s.algorithm = koopman::qpAlgorithmFromString(algorithm.toStdString());
        koopman::KoopmanMpc mpc(p, s);
        const Vector z = Vector::LinSpaced(8, -0.9, 0.9);
        const Matrix preview = randomPreview(10, 6) * 1.2;
        const Vector uPrev = Vector::Zero(2);
        Matrix h;
        Vector g;
        costTerms(p, s, z, preview, uPrev, h, g);
        const koopman::MpcDecision decision = mpc.decide(z, preview, uPrev);
        QVERIFY2(!decision.late, decision.failure.c_str());
        const Vector& x = decision.plan;
        // J = xᵀHx + 2gᵀx: ∇J/2 = Hx + g. At the lower bound the gradient may only push
        // outwards (≥ 0), at the upper bound ≤ 0, and inside it vanishes.
        const Vector grad = h * x + g;
        const double tol = 1e-6 * std::max(1.0, g.cwiseAbs().maxCoeff());
        int active = 0;
        for (Index i = 0; i < x.size(); ++i) {
            QVERIFY(x(i) >= -0.05 - 1e-9 && x(i) <= 0.05 + 1e-9);
            if (x(i) <= -0.05 + 1e-7) {
                ++active;
                QVERIFY2(grad(i) >= -tol, qPrintable(QString::number(grad(i))));
            } else if (x(i) >= 0.05 - 1e-7) {
                ++active;
                QVERIFY2(grad(i) <= tol, qPrintable(QString::number(grad(i))));
            } else {
                QVERIFY2(std::abs(grad(i)) <= tol, qPrintable(QString::number(grad(i))));
            }
        }
        QVERIFY(active > 0);
        // The unconstrained minimizer leaves the box, so the bounds did matter.
        QVERIFY((-h.ldlt().solve(g)).cwiseAbs().maxCoeff() > 0.05);
    }

    void scalarModelFirstMoveByHand() {
        // z_{k+1} = 0.9 z + 0.5 u, y = z, N_p = 1: J(u) = q(0.9 z + 0.5 u − r)² + R u² +
        // S(u − u_prev)², so J'(u) = 0 gives u = (q·0.5·(r − 0.9 z) + S u_prev)/(q·0.25 + R + S).
        // With z = 0.2, r = 1, q = 1, R = 0.01, S = 1, u_prev = 0.1: 0.51 / 1.26.
        koopman::LiftedPredictor p;
        p.a = Matrix::Constant(1, 1, 0.9);
        p.b = Matrix::Constant(1, 1, 0.5);
        p.c = Matrix::Constant(1, 1, 1.0);
        p.embedding = {1, 1, 0};
        p.lift = [](const Vector& zeta) { return zeta; };
        koopman::MpcSettings s = koopman::defaultMpcSettings(1, 1);
        s.horizon = 1;
        s.budgetSeconds = 10.0;
        koopman::KoopmanMpc mpc(p, s);
        const Matrix y = Matrix::Constant(1, 1, 0.2), u = Matrix::Zero(1, 1);
        const Vector z = mpc.relift(y, u, 0);
        KW_EXPECT_NEAR(z(0), 0.2, 1e-15);
        const koopman::MpcDecision decision =
            mpc.decide(z, Matrix::Constant(1, 1, 1.0), Vector::Constant(1, 0.1));
        KW_EXPECT_NEAR(decision.u(0), 0.51 / 1.26, 1e-9);
        // The same model bounded at 0.3 moves to the bound (J is convex in u).
        s.uMax = Vector::Constant(1, 0.3);
        koopman::KoopmanMpc bounded(p, s);
        const koopman::MpcDecision atBound =
            bounded.decide(z, Matrix::Constant(1, 1, 1.0), Vector::Constant(1, 0.1));
        KW_EXPECT_NEAR(atBound.u(0), 0.3, 1e-9);
    }

    void outputBoundsByHand() {
        // The scalar model of scalarModelFirstMoveByHand (u* = 0.51/1.26, ŷ = 0.18 + 0.5 u* ≈
        // 0.382). An upper bound of 0.3 on ŷ allows u ≤ 0.24, a lower one of 0.5 asks u ≥ 0.64;
        // J is convex, so the plan sits on the bound, the slack unused.
        koopman::LiftedPredictor p;
        p.a = Matrix::Constant(1, 1, 0.9);
        p.b = Matrix::Constant(1, 1, 0.5);
        p.c = Matrix::Constant(1, 1, 1.0);
        p.embedding = {1, 1, 0};
        p.lift = [](const Vector& zeta) { return zeta; };
        const double inf = std::numeric_limits<double>::infinity();
        const auto decide = [&](double yMin, double yMax, double uMin) {
            koopman::MpcSettings s = koopman::defaultMpcSettings(1, 1);
            s.horizon = 1;
            s.budgetSeconds = 10.0;
            s.uMin = Vector::Constant(1, uMin);
            s.yMin = Vector::Constant(1, yMin);
            s.yMax = Vector::Constant(1, yMax);
            koopman::KoopmanMpc mpc(p, s);
            const koopman::MpcDecision d = mpc.decide(
                Vector::Constant(1, 0.2), Matrix::Constant(1, 1, 1.0), Vector::Constant(1, 0.1));
            if (d.late)
                qWarning("%s", d.failure.c_str());
            return d;
        };
        const koopman::MpcDecision open = decide(-inf, inf, -1.0);
        KW_EXPECT_NEAR(open.u(0), 0.51 / 1.26, 1e-6);
        const koopman::MpcDecision upper = decide(-inf, 0.3, -1.0);
        QVERIFY(!upper.late);
        KW_EXPECT_NEAR(upper.u(0), 0.24, 1e-6);
        QVERIFY(upper.boundSlack < 1e-6);
        const koopman::MpcDecision lower = decide(0.5, inf, -1.0);
        KW_EXPECT_NEAR(lower.u(0), 0.64, 1e-6);
        // Out of reach: with u ≥ 0 the output can not come below 0.18, so a bound of 0.1 is
        // widened by the slack (0.08 at u = 0) instead of leaving the QP without a solution.
        const koopman::MpcDecision unreachable = decide(-inf, 0.1, 0.0);
        QVERIFY(!unreachable.late);
        KW_EXPECT_NEAR(unreachable.u(0), 0.0, 1e-6);
        KW_EXPECT_NEAR(unreachable.boundSlack, 0.08, 1e-6);
    }

    void outputBoundsHoldOverTheHorizon() {
        // The 2-output test model, a preview far outside [-0.3, 0.3]: without bounds the plan's
        // predicted outputs leave the band, with them every one of F z + G U stays inside.
        const koopman::LiftedPredictor p = testPredictor(11);
        koopman::MpcSettings s = settings(6, 5.0);
        const Vector z = p.lift((Vector(6) << 0.1, -0.1, 0.0, 0.0, 0.0, 0.0).finished());
        const Matrix preview = 3.0 * randomPreview(6, 12);
        koopman::KoopmanMpc open(p, s);
        const Vector freePlan = open.decide(z, preview, Vector::Zero(2)).plan;
        const Vector freeOutputs = open.f() * z + open.g() * freePlan;
        QVERIFY(freeOutputs.cwiseAbs().maxCoeff() > 0.5);
        s.yMin = Vector::Constant(2, -0.3);
        s.yMax = Vector::Constant(2, 0.3);
        koopman::KoopmanMpc bounded(p, s);
        const koopman::MpcDecision d = bounded.decide(z, preview, Vector::Zero(2));
        QVERIFY2(!d.late, d.failure.c_str());
        const Vector outputs = bounded.f() * z + bounded.g() * d.plan;
        QVERIFY2(outputs.cwiseAbs().maxCoeff() <= 0.3 + 1e-6,
                 qPrintable(QString::number(outputs.cwiseAbs().maxCoeff(), 'g', 10)));
        QVERIFY(d.boundSlack < 1e-6);
    }

    void warmStartShiftsThePreviousPlan() {
        // A late solve applies the previous plan's next input: with a budget no solve can
        // meet, the first decision falls back on u_prev held, the later ones on the shift.
        const koopman::LiftedPredictor p = testPredictor(7);
        koopman::MpcSettings s = settings(5, 1.0);
        s.budgetSeconds = 1e-15;
        koopman::KoopmanMpc mpc(p, s);
        const Vector uPrev = (Vector(2) << 0.25, -0.5).finished();
        const koopman::MpcDecision first = mpc.decide(Vector::Zero(8), randomPreview(5, 8), uPrev);
        QVERIFY(first.late);
        QVERIFY(!first.failure.empty());
        QVERIFY(first.u == uPrev);
        for (Index i = 0; i < 5; ++i)
            QVERIFY(Vector(first.plan.segment(i * 2, 2)) == uPrev);
    }

    void boundsClipTheFallbackPlan() {
        // u_prev outside the (scaled) range: the fallback plan is clipped into it, so a late
        // solve never asks the rig for a duty the controller's own bounds forbid.
        const koopman::LiftedPredictor p = testPredictor(9);
        koopman::MpcSettings s = settings(3, 0.5);
        s.budgetSeconds = 1e-15;
        koopman::KoopmanMpc mpc(p, s);
        const koopman::MpcDecision d =
            mpc.decide(Vector::Zero(8), randomPreview(3, 10), Vector::Constant(2, 0.9));
        KW_EXPECT_NEAR(d.u(0), 0.5, 1e-15);
    }

    void refusesOtherModels_data() {
        QTest::addColumn<QString>("id");
        QTest::addColumn<QString>("reason");
        QTest::newRow("knm") << "nonlinear"
                             << "nonlinear in u";
        QTest::newRow("ssm") << "ssm"
                             << "Koopman linear or bilinear model";
    }
    void refusesOtherModels() {
        QFETCH(QString, id);
        QFETCH(QString, reason);
        koopman::SavedModel saved;
        saved.modelId = id.toStdString();
        try {
            (void)koopman::liftedPredictorOf(saved);
            QFAIL("accepted");
        } catch (const koopman::RefusedError& e) {
            QVERIFY2(QString::fromUtf8(e.what()).contains(reason), e.what());
            QVERIFY2(QString::fromUtf8(e.what()).contains(id), e.what());
        }
    }

    void bilinearWithoutHIsTheLinearController() {
        // A KBM whose H_i vanish is the KLM: the same plans, sample after sample (the SQP
        // step's linearization is then exact).
        const koopman::LiftedPredictor linear = testPredictor(13);
        koopman::LiftedPredictor bilinear = linear;
        bilinear.h.assign(2, Matrix::Zero(8, 8));
        koopman::KoopmanMpc a(linear, settings(6, 0.3)), b(bilinear, settings(6, 0.3));
        Vector z = Vector::LinSpaced(8, -0.4, 0.7), u = Vector::Zero(2);
        for (int k = 0; k < 5; ++k) {
            const Matrix preview = randomPreview(6, 20 + k);
            const koopman::MpcDecision da = a.decide(z, preview, u);
            const koopman::MpcDecision db = b.decide(z, preview, u);
            QVERIFY(!da.late && !db.late);
            for (Index i = 0; i < da.plan.size(); ++i)
                KW_EXPECT_NEAR(db.plan(i), da.plan(i), 1e-9);
            u = da.u;
            z = linear.a * z + linear.b * u;
        }
    }

    void bilinearLinearizationMatchesTheRollout() {
        // Along a nominal plan Ū the offset and G reproduce the bilinear rollout's outputs
        // (w + G Ū = Ȳ) and its derivatives (central differences); the Hessian is
        // GᵀQ̄G + R̄ + DᵀS̄D of that G.
        koopman::LiftedPredictor p = testPredictor(15);
        std::mt19937 gen(16);
        std::uniform_real_distribution<double> uni(-0.2, 0.2);
        p.h.assign(2, Matrix());
        for (Matrix& h : p.h)
            h = Matrix::NullaryExpr(8, 8, [&] { return uni(gen); });
        const int np = 5;
        koopman::KoopmanMpc mpc(p, settings(np, 1.0));
        const Vector z = Vector::LinSpaced(8, -0.6, 0.5);
        const Vector nominal = Vector::NullaryExpr(np * 2, [&] { return 2.0 * uni(gen); });
        const auto rollout = [&](const Vector& plan) {
            Vector state = z, y(np * 2);
            for (Index j = 0; j < np; ++j) {
                const Vector u = plan.segment(j * 2, 2);
                Vector next = p.a * state + p.b * u;
                for (Index i = 0; i < 2; ++i)
                    next += u(i) * (p.h[std::size_t(i)] * state);
                state = next;
                y.segment(j * 2, 2) = p.c * state;
            }
            return y;
        };
        mpc.linearize(z, nominal);
        const Vector yBar = rollout(nominal);
        const Vector reproduced = mpc.offset() + mpc.g() * nominal;
        for (Index i = 0; i < yBar.size(); ++i)
            KW_EXPECT_NEAR(reproduced(i), yBar(i), 1e-12);
        const double step = 1e-6;
        for (Index j = 0; j < nominal.size(); ++j) {
            Vector up = nominal, down = nominal;
            up(j) += step;
            down(j) -= step;
            const Vector derivative = (rollout(up) - rollout(down)) / (2 * step);
            for (Index i = 0; i < derivative.size(); ++i)
                QVERIFY2(std::abs(mpc.g()(i, j) - derivative(i)) < 1e-7,
                         qPrintable(QStringLiteral("G(%1,%2) = %3, finite difference %4")
                                        .arg(i)
                                        .arg(j)
                                        .arg(mpc.g()(i, j))
                                        .arg(derivative(i))));
        }
        // settings(): q = 1.5, r = 0.02, s = 0.7 on every channel.
        Matrix expected =
            1.5 * mpc.g().transpose() * mpc.g() + 0.7 * difference(np).transpose() * difference(np);
        expected.diagonal().array() += 0.02;
        QVERIFY((mpc.hessian() - expected).cwiseAbs().maxCoeff() < 1e-12);
    }

    void badSettingsAreRefused() {
        const koopman::LiftedPredictor p = testPredictor(11);
        koopman::MpcSettings s = settings(0, 1.0);
        QVERIFY_THROWS_EXCEPTION(koopman::InputError, koopman::KoopmanMpc(p, s));
        s = settings(5, 1.0);
        s.r = Vector::Constant(3, 0.1);
        QVERIFY_THROWS_EXCEPTION(koopman::InputError, koopman::KoopmanMpc(p, s));
        s = settings(5, 1.0);
        s.uMin(1) = 2.0;
        QVERIFY_THROWS_EXCEPTION(koopman::InputError, koopman::KoopmanMpc(p, s));
        QVERIFY_THROWS_EXCEPTION(koopman::InputError, (void)koopman::qpAlgorithmFromString("x"));
    }
};

QTEST_GUILESS_MAIN(KoopmanMpcTest)
#include "KoopmanMpcTest.moc"
