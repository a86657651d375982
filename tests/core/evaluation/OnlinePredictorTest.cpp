// The live overlay's predictor (OnlinePredictor.h) against independent computations: a KLM
// fitted on a virtual soft2d session, fed its test run one sample at a time, gives the
// predictions of relifting at k−h and stepping A, B, C by hand (and of the model's own
// predictAhead over the whole run), and a running NRMSE equal to METHOD.md §7's over the same
// samples; a scalar linear model y_{k+1} = a y_k + b u_k is predicted in closed form; the
// SSM, bad sizes and a rig with other channels or another Ts are refused by name.
#include "CoreFactories.h"

#include "koopman/Error.h"
#include "koopman/control/KoopmanMpc.h"
#include "koopman/evaluation/OnlinePredictor.h"
#include "koopman/evaluation/SavedModel.h"
#include "koopman/evaluation/Score.h"
#include "koopman/rigs/RigSession.h"

#include <QtTest>

#include <cmath>

using koopman::Index;
using koopman::Matrix;
using koopman::Vector;

namespace {

koopman::SavedModel fitAndReload(const koopman::Session& session, const std::string& basis,
                                 int degree, int delays) {
    koopman::FitRequest r;
    r.config.basis = basis;
    r.config.model = "linear";
    r.config.delays = delays;
    r.config.basisParams = {{"degree", degree}};
    const koopman::PluginLookup lookup = kwtest::coreLookup();
    const koopman::FitOutcome outcome = koopman::runFit(session, r, lookup);
    // Through MODEL.json's text, as the panel reads a saved file.
    const nlohmann::json saved = koopman::savedModelJson(outcome, session, "test");
    return koopman::loadSavedModel(nlohmann::json::parse(saved.dump()), lookup);
}

double relativeGap(const Vector& a, const Vector& b) {
    return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

QString messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return QString::fromUtf8(e.what());
    }
    return {};
}

} // namespace

class OnlinePredictorTest : public QObject {
    Q_OBJECT

private slots:
    void matchesReliftingByHandOnAVirtualRun() {
        koopman::SimulationPlan plan = koopman::defaultSimulationPlan("soft2d");
        plan.samples = 900;
        plan.split = 700;
        const koopman::Session session = koopman::simulateSession(plan);
        const int d = 2, h = 7;
        const koopman::SavedModel saved = fitAndReload(session, "monomial", 2, d);
        const koopman::LiftedPredictor p = koopman::liftedPredictorOf(saved);

        // The run's test rows, physical units, as the recorder would deliver them.
        const koopman::Run& run = session.runs.front();
        const Index first = static_cast<Index>(run.split), K = run.t.size() - first;
        const Matrix u = run.u.bottomRows(K), y = run.y.bottomRows(K);
        const Matrix us = saved.scaling.scaleInputs(u), ys = saved.scaling.scaleOutputs(y);
        koopman::Part scaled;
        scaled.run = "test";
        scaled.t = run.t.tail(K);
        scaled.u = us;
        scaled.y = ys;
        const koopman::Trajectory own = saved.model->predictAhead(scaled, h);
        const koopman::Trajectory ownOne = saved.model->predictAhead(scaled, 1);
        QVERIFY(!own.diverged && !ownOne.diverged);

        koopman::OnlinePredictor online(saved, h);
        QCOMPARE(online.delays(), d);
        Matrix measuredH(0, y.cols()), predictedH(0, y.cols());
        Matrix measured1(0, y.cols()), predicted1(0, y.cols());
        koopman::OnlinePrediction last;
        int hCount = 0, oneCount = 0;
        for (Index k = 0; k < K; ++k) {
            last = online.push(u.row(k).transpose(), y.row(k).transpose());
            QCOMPARE(last.sample, k);
            QCOMPARE(last.hStep.has_value(), k >= d + h);
            QCOMPARE(last.oneStep.has_value(), k >= d + 1);
            const auto byHand = [&](int steps) {
                Vector z = p.lift(p.embedding.at(ys, us, k - steps));
                for (int s = 0; s < steps; ++s)
                    z = p.a * z + p.b * us.row(k - steps + s).transpose();
                return Vector(saved.scaling.unscaleOutputs((p.c * z).transpose()).row(0));
            };
            if (last.hStep) {
                ++hCount;
                QVERIFY2(relativeGap(*last.hStep, byHand(h)) < 1e-12,
                         qPrintable(QString::number(k)));
                const Vector viaModel = saved.scaling.unscaleOutputs(own.y.row(k)).row(0);
                QVERIFY(relativeGap(*last.hStep, viaModel) < 1e-12);
                measuredH.conservativeResize(hCount, Eigen::NoChange);
                predictedH.conservativeResize(hCount, Eigen::NoChange);
                measuredH.row(hCount - 1) = y.row(k);
                predictedH.row(hCount - 1) = last.hStep->transpose();
            }
            if (last.oneStep) {
                ++oneCount;
                QVERIFY(relativeGap(*last.oneStep, byHand(1)) < 1e-12);
                const Vector viaModel = saved.scaling.unscaleOutputs(ownOne.y.row(k)).row(0);
                QVERIFY(relativeGap(*last.oneStep, viaModel) < 1e-12);
                measured1.conservativeResize(oneCount, Eigen::NoChange);
                predicted1.conservativeResize(oneCount, Eigen::NoChange);
                measured1.row(oneCount - 1) = y.row(k);
                predicted1.row(oneCount - 1) = last.oneStep->transpose();
            }
        }
        QCOMPARE(hCount, int(K - d - h));
        QCOMPARE(oneCount, int(K - d - 1));
        // §7's NRMSE directly over the same samples, and through the model's scored rows.
        const auto directH = koopman::nrmsePerOutput(measuredH, predictedH);
        const auto direct1 = koopman::nrmsePerOutput(measured1, predicted1);
        const auto scaledH =
            koopman::nrmsePerOutput(ys.bottomRows(K - d - h), own.y.bottomRows(K - d - h));
        QCOMPARE(last.hStepNrmse.size(), directH.size());
        for (std::size_t j = 0; j < directH.size(); ++j) {
            QVERIFY(last.hStepNrmse[j] && directH[j] && last.oneStepNrmse[j] && direct1[j]);
            QVERIFY(std::abs(*last.hStepNrmse[j] - *directH[j]) < 1e-12 * *directH[j]);
            QVERIFY(std::abs(*last.oneStepNrmse[j] - *direct1[j]) < 1e-12 * *direct1[j]);
            QVERIFY(std::abs(*last.hStepNrmse[j] - *scaledH[j]) < 1e-9 * *scaledH[j]);
            // A model that describes the rig predicts one step better than seven.
            QVERIFY(*last.oneStepNrmse[j] < *last.hStepNrmse[j]);
        }

        // cut(): the history goes, the score stays; reset(): both go (a new run).
        online.cut();
        const koopman::OnlinePrediction afterCut =
            online.push(u.row(0).transpose(), y.row(0).transpose());
        QVERIFY(!afterCut.oneStep && !afterCut.hStep);
        QCOMPARE(*afterCut.hStepNrmse.front(), *last.hStepNrmse.front());
        online.reset();
        const koopman::OnlinePrediction fresh =
            online.push(u.row(0).transpose(), y.row(0).transpose());
        QCOMPARE(fresh.sample, Index(0));
        QVERIFY(!fresh.oneStep && !fresh.hStep);
        QVERIFY(!fresh.oneStepNrmse.front() && !fresh.hStepNrmse.front());
    }

    void scalarLinearModelInClosedForm() {
        // y_{k+1} = a y_k + b u_k, noise-free: a KLM with d = 0 on a degree-1 basis holds it
        // exactly, so ŷ_k = a y_{k−1} + b u_{k−1} and ŷ_k^(h) = a^h y_{k−h} + Σ a^{h−1−s} b
        // u_{k−h+s}.
        const double a = 0.9, b = 0.25;
        const Index K = 400;
        koopman::Session session;
        session.name = "scalar";
        session.samplePeriod = 0.1;
        session.inputs = {{"u", "counts"}};
        session.outputs = {{"y", "deg"}};
        koopman::Run run;
        run.name = "run-001";
        run.role = koopman::RunRole::Train;
        run.t = Vector::LinSpaced(K, 0.0, 0.1 * double(K - 1));
        run.u.resize(K, 1);
        run.y.resize(K, 1);
        run.aux.resize(K, 0);
        double yk = 1.0;
        for (Index k = 0; k < K; ++k) {
            run.u(k, 0) = std::sin(0.37 * double(k)) + 0.5 * std::cos(0.11 * double(k));
            run.y(k, 0) = yk;
            yk = a * yk + b * run.u(k, 0);
        }
        session.runs.push_back(run);
        const koopman::SavedModel saved = fitAndReload(session, "monomial", 1, 0);
        const int h = 4;
        koopman::OnlinePredictor online(saved, h);
        QCOMPARE(online.delays(), 0);
        for (Index k = 0; k < K; ++k) {
            const auto out = online.push(run.u.row(k).transpose(), run.y.row(k).transpose());
            QCOMPARE(out.oneStep.has_value(), k >= 1);
            QCOMPARE(out.hStep.has_value(), k >= h);
            if (out.oneStep)
                QVERIFY(std::abs((*out.oneStep)(0) - (a * run.y(k - 1, 0) + b * run.u(k - 1, 0))) <
                        1e-9);
            if (out.hStep) {
                double expected = std::pow(a, h) * run.y(k - h, 0);
                for (int s = 0; s < h; ++s)
                    expected += std::pow(a, h - 1 - s) * b * run.u(k - h + s, 0);
                QVERIFY(std::abs((*out.hStep)(0) - expected) < 1e-9);
                // One scored sample has a measured range of 0: no NRMSE yet (§7), not NaN.
                // After that the data are the model: rounding only.
                if (k == h)
                    QVERIFY(!out.hStepNrmse[0]);
                else
                    QVERIFY(out.hStepNrmse[0] && *out.hStepNrmse[0] < 1e-8);
            }
        }
    }

    void constantOutputHasNoNrmse() {
        koopman::RunningNrmse score(2);
        QVERIFY(!score.perOutput()[0] && !score.perOutput()[1]);
        score.add(Vector::Constant(2, 3.0), Vector::Constant(2, 2.0));
        score.add((Vector(2) << 3.0, 5.0).finished(), (Vector(2) << 2.0, 5.0).finished());
        const auto per = score.perOutput();
        QVERIFY(!per[0]); // range 0: null, never NaN
        QVERIFY(per[1]);
        QCOMPARE(*per[1], std::sqrt(0.5) / 2.0);
    }

    void refusesWhatItCannotPredict() {
        koopman::SimulationPlan plan = koopman::defaultSimulationPlan("soft2d");
        plan.samples = 300;
        plan.split = 250;
        const koopman::Session session = koopman::simulateSession(plan);
        koopman::SavedModel saved = fitAndReload(session, "monomial", 1, 1);
        QVERIFY(messageOf([&] { koopman::OnlinePredictor bad(saved, 0); }).contains("horizon"));
        koopman::OnlinePredictor online(saved, 3);
        QVERIFY(messageOf([&] {
                    (void)online.push(Vector::Zero(2), Vector::Zero(1));
                }).contains("2 inputs"));

        // The rig's channels and Ts against the model's.
        koopman::ChannelList ins = session.inputs, outs = session.outputs;
        koopman::checkRigMatchesModel(saved, ins, outs, session.samplePeriod);
        outs.front().name = "bend";
        const QString named = messageOf(
            [&] { koopman::checkRigMatchesModel(saved, ins, outs, session.samplePeriod); });
        QVERIFY2(named.contains("output channel 1") && named.contains("'bend'") &&
                     named.contains(QString::fromStdString(session.outputs.front().name)),
                 qPrintable(named));
        const QString ts = messageOf(
            [&] { koopman::checkRigMatchesModel(saved, session.inputs, session.outputs, 0.05); });
        QVERIFY2(ts.contains("sample period") && ts.contains("0.05"), qPrintable(ts));
        ins.push_back({"extra", "counts"});
        QVERIFY(messageOf([&] {
                    koopman::checkRigMatchesModel(saved, ins, session.outputs,
                                                  session.samplePeriod);
                }).contains("input channel"));

        saved.modelId = "ssm";
        QVERIFY(messageOf([&] { koopman::OnlinePredictor ssm(saved, 3); }).contains("ssm"));
    }
};

QTEST_GUILESS_MAIN(OnlinePredictorTest)
#include "OnlinePredictorTest.moc"
