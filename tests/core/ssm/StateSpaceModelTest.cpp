// The state-space baseline (METHOD.md §6/§7): N4SID on a known 4th-order system, the order
// by the singular-value gap, the B/D/x0 least squares, the initial-state fit, h-step
// prediction, save/load and the degenerate inputs.
#include "TestSupport.h"

#include "koopman/Error.h"
#include "koopman/models/N4sid.h"
#include "koopman/models/StateSpaceModel.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>

#include <QObject>
#include <QtTest>

#include <algorithm>
#include <atomic>
#include <complex>
#include <random>

using namespace koopman;

namespace {

/// Two lightly damped modes, poles 0.9 ± 0.3i (|λ| ≈ 0.949) and 0.7 ± 0.5i (|λ| ≈ 0.860).
LtiSystem trueSystem(Index outputs, Index inputs) {
    LtiSystem s;
    s.A = Matrix::Zero(4, 4);
    s.A.block(0, 0, 2, 2) << 0.9, 0.3, -0.3, 0.9;
    s.A.block(2, 2, 2, 2) << 0.7, 0.5, -0.5, 0.7;
    Matrix B(4, 2), C(2, 4), D(2, 2);
    B << 1.0, -0.4, 0.5, 0.8, -0.7, 0.3, 1.2, -0.9;
    C << 1.0, 0.0, 0.8, 0.3, -0.2, 0.6, 0.0, 1.1;
    D << 0.2, -0.1, 0.0, 0.3;
    s.B = B.leftCols(inputs);
    s.C = C.topRows(outputs);
    s.D = D.topLeftCorner(outputs, inputs);
    return s;
}

/// White input, uniform in [offset − 1, offset + 1], METHOD.md §4's random numbers.
Matrix whiteInput(Index samples, Index inputs, std::uint64_t seed, double offset) {
    std::mt19937_64 g(seed);
    Matrix u(samples, inputs);
    for (Index k = 0; k < samples; ++k)
        for (Index j = 0; j < inputs; ++j)
            u(k, j) = offset - 1.0 + 2.0 * (static_cast<double>(g() >> 11) * 0x1.0p-53);
    return u;
}

Part makePart(const Matrix& u, const Matrix& y, const std::string& run) {
    Part p;
    p.run = run;
    p.t = Vector::LinSpaced(u.rows(), 0.0, 0.1 * static_cast<double>(u.rows() - 1));
    p.u = u;
    p.y = y;
    return p;
}

/// The run is one period of a periodic input from its periodic steady state (x_K = x_0): then
/// the sample means satisfy ȳ = G(1) ū exactly, and the mean-removed data are exactly LTI.
Part periodicPart(const LtiSystem& sys, const Matrix& u, const std::string& run) {
    const Index K = u.rows(), nx = sys.order();
    Matrix power = Matrix::Identity(nx, nx);
    for (Index k = 0; k < K; ++k)
        power = sys.A * power;
    const Vector forced = sys.advance(Vector::Zero(nx), u, K);
    const Vector x0 = (Matrix::Identity(nx, nx) - power).lu().solve(forced);
    return makePart(u, sys.simulate(x0, u), run);
}

std::vector<std::complex<double>> sortedPoles(const Matrix& A) {
    const Eigen::EigenSolver<Matrix> es(A);
    std::vector<std::complex<double>> p(es.eigenvalues().data(),
                                        es.eigenvalues().data() + es.eigenvalues().size());
    std::sort(p.begin(), p.end(), [](auto a, auto b) {
        return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
    });
    return p;
}

/// Largest |difference| between the sorted poles of two systems (inf if the orders differ).
double poleError(const Matrix& A, const Matrix& reference) {
    const auto a = sortedPoles(A), b = sortedPoles(reference);
    if (a.size() != b.size())
        return std::numeric_limits<double>::infinity();
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i)
        worst = std::max(worst, std::abs(a[i] - b[i]));
    return worst;
}

/// Combined NRMSE (METHOD.md §7) on rows first … K−1.
double nrmse(const Matrix& measured, const Matrix& predicted, Index first) {
    const Index rows = measured.rows() - first;
    double combined = 0.0;
    for (Index j = 0; j < measured.cols(); ++j) {
        const Vector y = measured.col(j).tail(rows), yh = predicted.col(j).tail(rows);
        const double range = y.maxCoeff() - y.minCoeff();
        const double e = std::sqrt((y - yh).squaredNorm() / static_cast<double>(rows)) / range;
        combined += e * e;
    }
    return std::sqrt(combined);
}

ModelConfig ssmConfig(int order = 0) {
    ModelConfig c;
    c.model = "ssm";
    if (order != 0) // 0: by the singular-value gap, the default
        c.modelParams["order"] = order;
    c.delays = 1;
    return c;
}

} // namespace

class StateSpaceModelTest : public QObject {
    Q_OBJECT

private slots:
    void orderFromGapPicksTheLargestLogGap() {
        Vector s(12);
        s << 10.0, 5.0, 4.0, 0.01, 0.005, 0.004, 0.003, 0.002, 0.001, 0.0009, 1e-12, 1e-13;
        // log 4 − log 0.01 = 5.99 beats every other gap among the first ten; the gap 10→11
        // (0.0009 → 1e-12) is outside them.
        QCOMPARE(orderFromGap(s), 3);
        Vector zeros(10);
        zeros << 3.0, 2.0, 1.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
        QCOMPARE(orderFromGap(zeros), 4);
        QCOMPARE(maximalOrder(10, 1), 9);
        QCOMPARE(maximalOrder(10, 2), 18);
    }

    void initialStateWindowFollowsMethod() {
        QCOMPARE(initialStateWindow(30, 4), Index(30));
        QCOMPARE(initialStateWindow(1000, 4), Index(50));
        QCOMPARE(initialStateWindow(1000, 9), Index(90));
    }

    void initialStateFitRecoversTheState() {
        const LtiSystem sys = trueSystem(1, 1);
        Vector x0(4);
        x0 << 0.7, -1.3, 0.4, 2.0;
        const Matrix u = whiteInput(200, 1, 5, 0.0);
        const Matrix y = sys.simulate(x0, u);
        const Vector fitted = fitInitialState(sys, u, y, 50);
        QVERIFY((fitted - x0).cwiseAbs().maxCoeff() < 1e-9);
        // Fewer samples than states: min-norm, finite, and the first samples still fit.
        const Vector shortFit = fitInitialState(sys, u, y, 2);
        QVERIFY(shortFit.allFinite());
        QVERIFY((sys.simulate(shortFit, u.topRows(2)) - y.topRows(2)).norm() < 1e-9);
    }

    void noiseFreeIdentificationRecoversPoles_data() {
        QTest::addColumn<int>("outputs");
        QTest::addColumn<int>("inputs");
        QTest::newRow("siso") << 1 << 1;
        QTest::newRow("two outputs") << 2 << 1;
        QTest::newRow("2x2") << 2 << 2;
    }

    void noiseFreeIdentificationRecoversPoles() {
        QFETCH(int, outputs);
        QFETCH(int, inputs);
        const LtiSystem sys = trueSystem(outputs, inputs);
        // Two parts of different length and offset: stacked, never joined across the cut.
        std::vector<Part> train{periodicPart(sys, whiteInput(1500, inputs, 1, 0.3), "a"),
                                periodicPart(sys, whiteInput(700, inputs, 2, -0.2), "b")};
        StateSpaceModel model(ssmConfig());
        model.fit(train);
        QCOMPARE(model.system().order(), Index(4));
        QCOMPARE(*model.dimensions().order, 4);
        QCOMPARE(model.dimensions().regressorDim, std::uint64_t(4 + inputs));
        QVERIFY(!model.dimensions().basisDim && !model.dimensions().liftedDim);
        QVERIFY2(poleError(model.system().A, sys.A) < 1e-6,
                 qPrintable(QString::number(poleError(model.system().A, sys.A))));
        // D is invariant under the state basis: recovered too.
        QVERIFY((model.system().D - sys.D).cwiseAbs().maxCoeff() < 1e-6);

        // The free run from the fitted initial state reproduces the true system, on the
        // training parts and on a fresh part with its own initial state and a different input.
        for (const Part& part : train) {
            const Trajectory t = model.simulate(part);
            QVERIFY(!t.diverged);
            QCOMPARE(t.first, Index(0));
            QCOMPARE(t.y.rows(), part.y.rows());
            QVERIFY(nrmse(part.y, t.y, 2) < 1e-6);
        }
        Vector x0 = Vector::Constant(4, 0.5);
        const Matrix uTest = whiteInput(400, inputs, 9, 0.1);
        const Part test = makePart(uTest, sys.simulate(x0, uTest), "test");
        QVERIFY(nrmse(test.y, model.simulate(test).y, 2) < 1e-6);
    }

    void noisyOutputsKeepPolesClose() {
        const LtiSystem sys = trueSystem(1, 1);
        Part part = periodicPart(sys, whiteInput(6000, 1, 3, 0.0), "noisy");
        std::mt19937_64 g(11);
        std::normal_distribution<double> noise(0.0, 0.01);
        for (Index k = 0; k < part.y.rows(); ++k)
            part.y(k, 0) += noise(g);
        StateSpaceModel model(ssmConfig(4));
        model.fit({part});
        QVERIFY2(poleError(model.system().A, sys.A) < 1e-2,
                 qPrintable(QString::number(poleError(model.system().A, sys.A))));
        // The automatic order still sees the gap after the fourth singular value.
        StateSpaceModel automatic(ssmConfig());
        automatic.fit({part});
        QCOMPARE(automatic.system().order(), Index(4));
    }

    void inputMatricesFitTheTrueFreeRun() {
        // Given the true A and C, the output-error regression returns the true B, D and the
        // parts' own initial states (exact data, no mean removal at this level).
        const LtiSystem sys = trueSystem(2, 2);
        Vector xa(4), xb(4);
        xa << 1.0, -0.5, 0.2, 0.0;
        xb << -0.3, 0.0, 0.9, 0.4;
        const Matrix ua = whiteInput(300, 2, 21, 0.0), ub = whiteInput(200, 2, 22, 0.0);
        std::vector<IoSegment> segments{{ua, sys.simulate(xa, ua)}, {ub, sys.simulate(xb, ub)}};
        Matrix B, D;
        std::vector<Vector> x0;
        fitInputMatrices(segments, sys.A, sys.C, B, D, x0);
        QVERIFY((B - sys.B).cwiseAbs().maxCoeff() < 1e-9);
        QVERIFY((D - sys.D).cwiseAbs().maxCoeff() < 1e-9);
        QCOMPARE(x0.size(), std::size_t(2));
        QVERIFY((x0[0] - xa).cwiseAbs().maxCoeff() < 1e-9);
        QVERIFY((x0[1] - xb).cwiseAbs().maxCoeff() < 1e-9);

        // Parts shorter than n_x / n samples: their x0 is under-determined (min-norm), they
        // still fit their own samples, and B, D stay exact (each part's x0 is eliminated on
        // its own rows before B and D are solved).
        const Matrix u1 = whiteInput(1, 2, 23, 0.0);
        segments.push_back({u1, sys.simulate(xa, u1)});
        fitInputMatrices(segments, sys.A, sys.C, B, D, x0);
        QCOMPARE(x0.size(), std::size_t(3));
        QVERIFY((B - sys.B).cwiseAbs().maxCoeff() < 1e-9);
        QVERIFY((x0[1] - xb).cwiseAbs().maxCoeff() < 1e-9);
        QVERIFY((sys.C * x0[2] + D * u1.transpose() - segments[2].y.transpose()).norm() < 1e-9);
    }

    void stateRegressionGivesAandCFromTheLqFactor() {
        // Exact data of the 4th-order system (one part from its periodic steady state): the
        // LQ factor of [U_f; U_p; Y_p; Y_f] built here by a plain QR of Hᵀ, the projection has
        // four singular values above rounding, and the state regression on Γ = the first four
        // left singular vectors gives the true poles; with Γ T (T orthogonal, another
        // orthonormal basis of the same space) it gives Tᵀ A T and C T, as a state regression
        // must (X_s and X_{s+1} both change by Tᵀ).
        const int s = 10;
        const LtiSystem sys = trueSystem(1, 1);
        const Part part = periodicPart(sys, whiteInput(600, 1, 5, 0.0), "lq");
        const Index columns = part.u.rows() - 2 * s + 1;
        Matrix Ht(columns, 4 * s);
        for (Index t = 0; t < columns; ++t)
            for (int r = 0; r < s; ++r) {
                Ht(t, r) = part.u(t + s + r, 0);         // U_f
                Ht(t, s + r) = part.u(t + r, 0);         // U_p
                Ht(t, 2 * s + r) = part.y(t + r, 0);     // Y_p
                Ht(t, 3 * s + r) = part.y(t + s + r, 0); // Y_f
            }
        const Eigen::HouseholderQR<Matrix> qr(Ht);
        const Matrix L =
            qr.matrixQR().topRows(4 * s).triangularView<Eigen::Upper>().toDenseMatrix().transpose();
        const N4sidSubspace sub = n4sidSubspace(L, s, 1, 1);
        QCOMPARE(sub.singularValues.size(), Index(s));
        QVERIFY(sub.singularValues(3) > 1e-6 * sub.singularValues(0));
        QVERIFY(sub.singularValues(4) < 1e-9 * sub.singularValues(0));
        Matrix A, C;
        const Matrix gamma = sub.leftVectors.leftCols(4);
        systemFromStateRegression(L, gamma, s, 1, 1, A, C);
        QVERIFY2(poleError(A, sys.A) < 1e-8, qPrintable(QString::number(poleError(A, sys.A))));

        const Eigen::HouseholderQR<Matrix> rotation(whiteInput(4, 4, 6, 0.0));
        const Matrix T = rotation.householderQ();
        Matrix A2, C2;
        systemFromStateRegression(L, gamma * T, s, 1, 1, A2, C2);
        QVERIFY((A2 - T.transpose() * A * T).cwiseAbs().maxCoeff() < 1e-9);
        QVERIFY((C2 - C * T).cwiseAbs().maxCoeff() < 1e-9);
    }

    void predictAheadMatchesTheMeasuredOutputs() {
        const LtiSystem sys = trueSystem(1, 1);
        const Part part = periodicPart(sys, whiteInput(800, 1, 4, 0.0), "p");
        StateSpaceModel model(ssmConfig());
        model.fit({part});
        for (int h : {1, 5}) {
            const Trajectory t = model.predictAhead(part, h);
            QCOMPARE(t.first, Index(1 + h));
            QVERIFY(!t.diverged);
            // Windows of at least n_x samples determine the state exactly on exact data.
            const Index from = 3 + h;
            QVERIFY((t.y.bottomRows(part.y.rows() - from) - part.y.bottomRows(part.y.rows() - from))
                        .cwiseAbs()
                        .maxCoeff() < 1e-6);
        }
        QVERIFY_THROWS_EXCEPTION(InputError, (void)model.predictAhead(part, 0));
    }

    void saveAndLoadAreBitIdentical() {
        const LtiSystem sys = trueSystem(2, 1);
        Part part = periodicPart(sys, whiteInput(900, 1, 6, 0.2), "p");
        part.y.array() += 0.001 * whiteInput(900, 2, 7, 0.0).array(); // not an exact fit
        StateSpaceModel model(ssmConfig());
        model.fit({part});
        const std::string text = model.toJson().dump();
        const StateSpaceModel loaded = StateSpaceModel::fromJson(nlohmann::json::parse(text));
        QCOMPARE(loaded.system().order(), model.system().order());
        QVERIFY(loaded.system().A == model.system().A);
        QVERIFY(loaded.outputMean() == model.outputMean());
        QVERIFY(loaded.simulate(part).y == model.simulate(part).y);
        QVERIFY(loaded.predictAhead(part, 3).y == model.predictAhead(part, 3).y);
        QCOMPARE(loaded.config().delays, 1);

        nlohmann::json broken = nlohmann::json::parse(text);
        broken.erase("D");
        try {
            (void)StateSpaceModel::fromJson(broken);
            QFAIL("a saved model without D was accepted");
        } catch (const InputError& e) {
            QVERIFY2(std::string(e.what()).find("'D'") != std::string::npos, e.what());
        }
        broken = nlohmann::json::parse(text);
        broken["B"]["rows"] = 3;
        QVERIFY_THROWS_EXCEPTION(InputError, (void)StateSpaceModel::fromJson(broken));
    }

    void constantInputIsAClearErrorNeverNaN() {
        const LtiSystem sys = trueSystem(1, 1);
        const Matrix flat = Matrix::Constant(500, 1, 0.4);
        const Part constant = makePart(flat, sys.simulate(Vector::Constant(4, 0.3), flat), "flat");
        StateSpaceModel alone(ssmConfig());
        try {
            alone.fit({constant});
            QFAIL("a constant input was identified");
        } catch (const NumericalError& e) {
            QVERIFY2(std::string(e.what()).find("input channel 1 is constant") != std::string::npos,
                     e.what());
        }
        // Next to an exciting part it is simply one more part, and simulates finitely.
        StateSpaceModel model(ssmConfig());
        model.fit({periodicPart(sys, whiteInput(1000, 1, 8, 0.0), "a"), constant});
        const Trajectory t = model.simulate(constant);
        QVERIFY(!t.diverged);
        QVERIFY(t.y.allFinite());
        QVERIFY(model.system().A.allFinite() && model.system().B.allFinite());
    }

    void badRequestsAreInputErrors() {
        const LtiSystem sys = trueSystem(1, 1);
        const Part shortPart = periodicPart(sys, whiteInput(30, 1, 1, 0.0), "short");
        StateSpaceModel model(ssmConfig());
        try {
            model.fit({shortPart});
            QFAIL("30 samples were enough for 40 Hankel columns");
        } catch (const InputError& e) {
            QVERIFY2(std::string(e.what()).find("Hankel columns") != std::string::npos, e.what());
        }
        StateSpaceModel tooHigh(ssmConfig(10));
        QVERIFY_THROWS_EXCEPTION(InputError,
                                 tooHigh.fit({periodicPart(sys, whiteInput(500, 1, 1, 0.0), "a")}));
        QVERIFY_THROWS_EXCEPTION(InputError, (void)model.simulate(shortPart)); // not fitted
        QVERIFY_THROWS_EXCEPTION(InputError, StateSpaceModel(ssmConfig(-1)));
    }

    void cancelledFitStops() {
        const LtiSystem sys = trueSystem(1, 1);
        const std::atomic<bool> cancelled{true};
        StateSpaceModel model(ssmConfig());
        QVERIFY_THROWS_EXCEPTION(
            CancelledError,
            model.fit({periodicPart(sys, whiteInput(3000, 1, 1, 0.0), "a")}, &cancelled));
        QVERIFY(!model.fitted());
    }

    void unstableModelDivergesCleanly() {
        nlohmann::json saved{{"model", "ssm"}, {"delays", 1}};
        const auto scalar = [](double v) {
            return nlohmann::json{{"rows", 1}, {"cols", 1}, {"data", {v}}};
        };
        saved["A"] = scalar(1.5);
        saved["B"] = scalar(1.0);
        saved["C"] = scalar(1.0);
        saved["D"] = scalar(0.0);
        saved["input_mean"] = scalar(0.0);
        saved["output_mean"] = scalar(0.0);
        const StateSpaceModel model = StateSpaceModel::fromJson(saved);
        const Matrix u = Matrix::Constant(200, 1, 1.0);
        const Part part = makePart(u, Matrix::Constant(200, 1, 0.5), "p");
        const Trajectory t = model.simulate(part);
        QVERIFY(t.diverged);
        QVERIFY(t.divergedAt > 0 && t.divergedAt < 200);
        QVERIFY(t.y.allFinite());
    }

    void estimateCountsTheStreamedLq() {
        ModelConfig c = ssmConfig(4);
        c.inputs = 1;
        c.outputs = 1;
        const ResourceEstimate small = StateSpaceModel::estimateFor(c, 1000, 1000);
        const ResourceEstimate large = StateSpaceModel::estimateFor(c, 100000, 1000);
        // Streaming: the LQ's memory does not grow with the data (only the mean-removed copy
        // of the data does, 8·(m+n) bytes a sample); the work grows linearly.
        QCOMPARE(large.bytes - small.bytes, 8.0 * 2.0 * (100000 - 1000));
        QVERIFY(large.flops > 50.0 * small.flops);
        QVERIFY(small.bytes > 8.0 * 2048 * 40);
        QVERIFY(!small.breakdown.empty());
    }
};

QTEST_GUILESS_MAIN(StateSpaceModelTest)
#include "StateSpaceModelTest.moc"
