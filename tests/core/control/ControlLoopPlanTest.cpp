// The predicted outputs a ControlLoop hands out after each plan (the GUI's prediction over the
// horizon), against an independent computation: a second controller with the same settings
// plans from the state computed here (relifted, stepped once with the applied input, as
// docs/control.md "The computation delay" says), and the condensed prediction F z + G U of
// that plan, unscaled by hand with the channel scales, must be what the loop reports, sample
// by sample from the state it starts at; nothing is reported before a plan exists, and a held
// input (a sample missing from ζ_k) leaves the previous plan in place.
#include "TestPredictor.h"
#include "TestSupport.h"

#include "koopman/control/ControlLoop.h"
#include "koopman/control/KoopmanMpc.h"
#include "koopman/evaluation/SavedModel.h"

#include <Eigen/Dense>
#include <QtTest>

#include <random>

using koopman::Index;
using koopman::Matrix;
using koopman::Vector;

namespace {

using kwtest::testPredictor;

koopman::MpcSettings testSettings() {
    koopman::MpcSettings s = koopman::defaultMpcSettings(2, 2, 1.0, 0.01, 1.0);
    s.horizon = 6;
    s.uMin = Vector::Constant(2, -1.0); // the rig channels' MIN … MAX, scaled
    s.uMax = Vector::Constant(2, 1.0);
    s.budgetSeconds = 10.0;
    return s;
}

// Physical = center + half · scaled, per channel.
const std::vector<koopman::ChannelScale> kInputs{{50.0, 40.0}, {-5.0, 2.0}};
const std::vector<koopman::ChannelScale> kOutputs{{30.0, 20.0}, {1.0, 0.25}};

} // namespace

class ControlLoopPlanTest : public QObject {
    Q_OBJECT

private slots:
    void plannedOutputsAreTheCondensedPrediction() {
        const koopman::LiftedPredictor p = testPredictor(3);
        koopman::SavedModel saved;
        saved.scaling = koopman::Scaling(kInputs, kOutputs);
        koopman::KoopmanMpc mpc(p, testSettings());
        std::mt19937 gen(4);
        std::uniform_real_distribution<double> uni(-0.9, 0.9);
        koopman::Reference reference;
        reference.values = Matrix::NullaryExpr(40, 2, [&] { return uni(gen); });
        for (Index k = 0; k < reference.values.rows(); ++k)
            for (Index j = 0; j < 2; ++j)
                reference.values(k, j) = kOutputs[std::size_t(j)].center +
                                         kOutputs[std::size_t(j)].half * reference.values(k, j);
        const std::vector<koopman::RigChannel> inputs{{"a", "", 10.0, 90.0}, {"b", "", -7.0, -3.0}};
        koopman::ControlLoop loop(saved, mpc, reference, inputs, 40);
        QCOMPARE(loop.plannedOutputs().first, Index(-1));

        // Samples 0 … 3 recorded in physical units; the scaled copies are computed here.
        Matrix yScaled(4, 2), uScaled(4, 2);
        for (Index k = 0; k < 4; ++k) {
            Vector y(2), u(2);
            for (Index j = 0; j < 2; ++j) {
                yScaled(k, j) = uni(gen);
                uScaled(k, j) = uni(gen);
                y(j) =
                    kOutputs[std::size_t(j)].center + kOutputs[std::size_t(j)].half * yScaled(k, j);
                u(j) =
                    kInputs[std::size_t(j)].center + kInputs[std::size_t(j)].half * uScaled(k, j);
            }
            loop.record(k, y, u);
        }
        (void)loop.decideNext(0); // k < d: the rig rests, no plan
        QCOMPARE(loop.plannedOutputs().first, Index(-1));
        (void)loop.decideNext(3);
        const koopman::PlannedOutputs planned = loop.plannedOutputs();
        QCOMPARE(planned.first, Index(4));
        QCOMPARE(planned.outputs.rows(), Index(7)); // ŷ_4 … ŷ_10
        QCOMPARE(planned.outputs.cols(), Index(2));

        // The same plan made independently: z_4 = A ψ(ζ_3) + B u_3, preview r_5 … r_10.
        koopman::KoopmanMpc twin(p, testSettings());
        const Vector z4 = p.step(twin.relift(yScaled, uScaled, 3), uScaled.row(3).transpose());
        Matrix preview = reference.preview(4, 6);
        for (Index i = 0; i < preview.rows(); ++i)
            for (Index j = 0; j < 2; ++j)
                preview(i, j) = (preview(i, j) - kOutputs[std::size_t(j)].center) /
                                kOutputs[std::size_t(j)].half;
        const koopman::MpcDecision decision = twin.decide(z4, preview, uScaled.row(3).transpose());
        const Vector condensed = twin.f() * z4 + twin.g() * decision.plan;
        const Vector now = p.c * z4;
        for (Index j = 0; j < 2; ++j) {
            const auto& s = kOutputs[std::size_t(j)];
            KW_EXPECT_NEAR(planned.outputs(0, j), s.center + s.half * now(j), 1e-9);
            for (Index i = 0; i < 6; ++i)
                KW_EXPECT_NEAR(planned.outputs(i + 1, j), s.center + s.half * condensed(i * 2 + j),
                               1e-9);
        }

        // Sample 5 arrives without 4 (lost on the line): the input is held, no new plan.
        loop.record(5, Vector::Constant(2, 30.0), Vector::Constant(2, 50.0));
        (void)loop.decideNext(5);
        QCOMPARE(loop.plannedOutputs().first, Index(4));
    }
};

QTEST_GUILESS_MAIN(ControlLoopPlanTest)
#include "ControlLoopPlanTest.moc"
