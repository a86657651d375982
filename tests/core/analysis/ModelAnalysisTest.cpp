// The analysis' numbers by a second route: eigenvalues against the closed form of a 2 x 2
// matrix, modes against the continuous pole they were made from, the Hessenberg frequency
// response against dense (zI − A)⁻¹B solves and the eigen-decomposition, the units of the
// scaling undone, the horizon curve's h = 1 against scoreAhead, the residual correlations and
// their band on residuals made to order.
#include "ScriptedModel.h"
#include "TestSupport.h"

#include "CoreFactories.h"
#include "koopman/analysis/FrequencyResponse.h"
#include "koopman/analysis/ModelAnalysis.h"
#include "koopman/analysis/Modes.h"
#include "koopman/analysis/PredictionDiagnostics.h"
#include "koopman/data/Part.h"
#include "koopman/evaluation/FitRunner.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <QtTest>

#include <cmath>
#include <complex>
#include <random>

using namespace koopman;
using Complex = std::complex<double>;

namespace {

constexpr double kPi = 3.14159265358979323846;

Matrix randomStable(Index n, std::mt19937& rng) {
    std::normal_distribution<double> g;
    Matrix a(n, n);
    for (Index i = 0; i < n; ++i)
        for (Index j = 0; j < n; ++j)
            a(i, j) = g(rng);
    Eigen::EigenSolver<Matrix> es(a, false);
    double r = 0.0;
    for (Index i = 0; i < n; ++i)
        r = std::max(r, std::abs(es.eigenvalues()(i)));
    return a * (0.95 / r);
}

Matrix randomMatrix(Index r, Index c, std::mt19937& rng) {
    std::normal_distribution<double> g;
    Matrix m(r, c);
    for (Index i = 0; i < r; ++i)
        for (Index j = 0; j < c; ++j)
            m(i, j) = g(rng);
    return m;
}

/// G(z) by a dense LU of (zI − A) per frequency.
Eigen::MatrixXcd directResponse(const Matrix& a, const Matrix& b, const Matrix& c, const Matrix& d,
                                Complex z) {
    Eigen::MatrixXcd m = -a.cast<Complex>();
    m.diagonal().array() += z;
    return c.cast<Complex>() * m.partialPivLu().solve(b.cast<Complex>()) + d.cast<Complex>();
}

/// G(z) = C V diag(1 / (z − λ)) V⁻¹ B + D.
Eigen::MatrixXcd eigenResponse(const Matrix& a, const Matrix& b, const Matrix& c, const Matrix& d,
                               Complex z) {
    Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(a.cast<Complex>());
    const Eigen::MatrixXcd v = es.eigenvectors();
    const Eigen::VectorXcd inv = (z - es.eigenvalues().array()).inverse();
    return c.cast<Complex>() * v * inv.asDiagonal() * v.partialPivLu().solve(b.cast<Complex>()) +
           d.cast<Complex>();
}

} // namespace

class ModelAnalysisTest : public QObject {
    Q_OBJECT

private slots:
    void eigenvaluesOfTwoByTwoMatchTheClosedForm() {
        Matrix a(2, 2);
        a << 0.9, -0.3, 0.2, 0.7;
        const double tr = a.trace(), det = a.determinant();
        const Complex root = std::sqrt(Complex(tr * tr - 4.0 * det));
        const Complex l1 = (tr + root) / 2.0, l2 = (tr - root) / 2.0;
        const auto ev = eigenvaluesByModulus(a);
        QCOMPARE(ev.size(), std::size_t(2));
        // A conjugate pair: +im first.
        const Complex plus = l1.imag() > 0 ? l1 : l2, minus = l1.imag() > 0 ? l2 : l1;
        QVERIFY(std::abs(ev[0] - plus) < 1e-12);
        QVERIFY(std::abs(ev[1] - minus) < 1e-12);
        QVERIFY(std::abs(spectralRadius(ev) - std::sqrt(det)) < 1e-12);
        QCOMPARE(modesOutsideUnitCircle(ev), 0);
    }

    void eigenvaluesAreSortedAndSatisfyTraceAndDeterminant() {
        std::mt19937 rng(7);
        const Matrix a = randomMatrix(9, 9, rng) * 0.4;
        const auto ev = eigenvaluesByModulus(a);
        Complex sum = 0.0, product = 1.0;
        for (std::size_t i = 0; i < ev.size(); ++i) {
            sum += ev[i];
            product *= ev[i];
            if (i > 0)
                QVERIFY(std::abs(ev[i - 1]) >= std::abs(ev[i]));
        }
        QVERIFY(std::abs(sum - a.trace()) < 1e-10);
        QVERIFY(std::abs(product - a.determinant()) < 1e-10);
    }

    void modeRecoversTheContinuousPole() {
        const double ts = 0.01, zeta = 0.3, fn = 4.0;
        const double wn = 2.0 * kPi * fn;
        const Complex s(-zeta * wn, wn * std::sqrt(1.0 - zeta * zeta));
        const Mode m = modeOf(std::exp(s * ts), ts);
        QVERIFY(std::abs(*m.naturalFrequency - fn) < 1e-10);
        QVERIFY(std::abs(*m.dampingRatio - zeta) < 1e-12);
        QVERIFY(std::abs(*m.timeConstant - 1.0 / (zeta * wn)) < 1e-10);
        QVERIFY(std::abs(*m.frequency - fn * std::sqrt(1.0 - zeta * zeta)) < 1e-10);
        // A real pole 0.5 per sample: tau = −1 / ln 0.5 samples, damping 1, no oscillation.
        const Mode r = modeOf(0.5, 1.0);
        QVERIFY(std::abs(*r.timeConstant + 1.0 / std::log(0.5)) < 1e-12);
        QVERIFY(std::abs(*r.dampingRatio - 1.0) < 1e-12);
        QCOMPARE(*r.frequency, 0.0);
        // λ = 1: s = 0, no damping ratio, no time constant; λ = 0: dies in one step.
        const Mode one = modeOf(1.0, 1.0);
        QVERIFY(!one.dampingRatio && !one.timeConstant);
        const Mode zero = modeOf(0.0, 1.0);
        QVERIFY(!zero.naturalFrequency);
        QCOMPARE(*zero.timeConstant, 0.0);
        // Unstable: a negative time constant.
        QVERIFY(*modeOf(1.2, 1.0).timeConstant < 0.0);
    }

    void frequencyResponseMatchesDirectSolvesAndTheEigenRoute() {
        std::mt19937 rng(11);
        for (Index n : {1, 2, 6, 30}) {
            const Matrix a = randomStable(n, rng), b = randomMatrix(n, 2, rng),
                         c = randomMatrix(3, n, rng), d = randomMatrix(3, 2, rng);
            const double ts = 0.02;
            const auto grid = defaultFrequencyGrid(ts);
            QCOMPARE(grid.size(), std::size_t(200));
            QCOMPARE(grid.back(), 25.0);
            const FrequencyResponse fr = frequencyResponse(a, b, c, d, grid, ts);
            for (std::size_t f = 0; f < grid.size(); f += 13) {
                const Complex z = std::polar(1.0, 2.0 * kPi * grid[f] * ts);
                const Eigen::MatrixXcd direct = directResponse(a, b, c, d, z);
                const Eigen::MatrixXcd eigen = eigenResponse(a, b, c, d, z);
                for (Index j = 0; j < 3; ++j)
                    for (Index i = 0; i < 2; ++i) {
                        const Complex g = fr.gain[std::size_t(j)][std::size_t(i)][f];
                        const double scale = std::max(1.0, std::abs(direct(j, i)));
                        QVERIFY2(std::abs(g - direct(j, i)) < 1e-10 * scale,
                                 qPrintable(QString("n %1 f %2").arg(n).arg(grid[f])));
                        QVERIFY(std::abs(g - eigen(j, i)) < 1e-8 * scale);
                    }
            }
        }
    }

    void firstOrderLagHasItsClosedForm() {
        // x+ = a x + (1 − a) u, y = x: G(z) = (1 − a) / (z − a), DC gain 1.
        Matrix a(1, 1), b(1, 1), c(1, 1), d = Matrix::Zero(1, 1);
        a << 0.8;
        b << 0.2;
        c << 1.0;
        const FrequencyResponse fr = frequencyResponse(a, b, c, d, {1e-6, 0.25, 0.5}, 1.0);
        const Complex low = 0.2 / (std::polar(1.0, 2.0 * kPi * 1e-6) - 0.8);
        QVERIFY(std::abs(fr.gain[0][0][0] - low) < 1e-14);
        QVERIFY(std::abs(fr.gain[0][0][0] - 1.0) < 1e-4);
        const Complex quarter = 0.2 / (Complex(0.0, 1.0) - 0.8);
        QVERIFY(std::abs(fr.gain[0][0][1] - quarter) < 1e-14);
        QVERIFY(std::abs(fr.gain[0][0][2] - 0.2 / (-1.0 - 0.8)) < 1e-14);
        QVERIFY(std::abs(std::abs(phaseDegrees(fr.gain[0][0][2])) - 180.0) < 1e-9);
    }

    void scalingIsUndoneIntoPhysicalUnits() {
        Matrix a(1, 1), b(1, 2), c(2, 1), d = Matrix::Zero(2, 2);
        a << 0.5;
        b << 1.0, 2.0;
        c << 1.0, -1.0;
        const FrequencyResponse scaled = frequencyResponse(a, b, c, d, {0.1}, 1.0);
        const Scaling scaling({{3.0, 2.0}, {-1.0, 4.0}}, {{10.0, 5.0}, {0.0, 0.5}});
        const FrequencyResponse physical = inPhysicalUnits(scaled, scaling);
        for (std::size_t j = 0; j < 2; ++j)
            for (std::size_t i = 0; i < 2; ++i) {
                const double factor = scaling.outputs()[j].half / scaling.inputs()[i].half;
                QVERIFY(std::abs(physical.gain[j][i][0] - scaled.gain[j][i][0] * factor) < 1e-15);
            }
    }

    void gridRejectsBadRanges() {
        QVERIFY_THROWS_EXCEPTION(InputError, logFrequencyGrid(0.0, 1.0, 10));
        QVERIFY_THROWS_EXCEPTION(InputError, logFrequencyGrid(2.0, 1.0, 10));
        QVERIFY_THROWS_EXCEPTION(InputError, logFrequencyGrid(0.1, 1.0, 0));
        const auto g = logFrequencyGrid(0.01, 10.0, 4);
        QVERIFY(std::abs(g[1] - 0.1) < 1e-15 && std::abs(g[2] - 1.0) < 1e-14 && g[3] == 10.0);
    }

    void horizonCurveStartsAtTheOneStepScore() {
        // Residual grows with the horizon: row k predicted from k − h has error 0.01·h·(k mod 3).
        const int delays = 1;
        std::vector<Part> parts;
        Matrix y(60, 2);
        for (Index k = 0; k < 60; ++k) {
            y(k, 0) = std::sin(0.3 * double(k));
            y(k, 1) = std::cos(0.2 * double(k));
        }
        parts.push_back(kwtest::makePart("r", y));
        // ScriptedModel's residual does not know h; firstScored = d + h differs, so the curve
        // is checked against scoreAhead itself.
        kwtest::ScriptedModel model(
            delays, [](const Part&, Index k, Index j) { return 0.01 * double((k + j) % 3); });
        const HorizonCurve curve = horizonCurve(model, parts, 5);
        QCOMPARE(curve.horizons.size(), std::size_t(5));
        for (int h = 1; h <= 5; ++h) {
            const PartSetScore s = scoreAhead(model, parts, h);
            QCOMPARE(*curve.nrmse[std::size_t(h - 1)], *s.nrmse);
        }
        QVERIFY_THROWS_EXCEPTION(InputError, horizonCurve(model, parts, 0));
    }

    void residualCorrelationsOfWhiteAndOfInputDrivenResiduals() {
        const Index k = 4001;
        std::mt19937 rng(3);
        std::normal_distribution<double> g;
        Part part;
        part.run = "r";
        part.t = Vector::LinSpaced(k, 0.0, double(k - 1));
        part.u = Matrix(k, 1);
        part.y = Matrix::Zero(k, 1);
        Vector white(k);
        for (Index i = 0; i < k; ++i) {
            part.u(i, 0) = g(rng);
            white(i) = g(rng);
        }
        // White residuals: lag 0 is 1, almost every other lag inside the band.
        kwtest::ScriptedModel whiteModel(0,
                                         [&](const Part&, Index row, Index) { return white(row); });
        const ResidualCorrelations w = residualCorrelations(whiteModel, {part}, 25);
        QCOMPARE(w.samples, k - 1);
        QVERIFY(std::abs(w.band - 2.58 / std::sqrt(double(k - 1))) < 1e-15);
        QVERIFY(std::abs(w.autocorrelation[0][0] - 1.0) < 1e-12);
        QVERIFY(w.autocorrelationOutside(0) <= 2);
        QVERIFY(w.crossCorrelationOutside(0, 0) <= 2);
        // Residual = the input two samples before (predicted − measured = −u_{k−2}): the
        // cross-correlation at lag 2 is 1 (up to the window's ends), the others small.
        kwtest::ScriptedModel lagModel(
            0, [&](const Part& p, Index row, Index) { return row >= 2 ? -p.u(row - 2, 0) : 0.0; });
        const ResidualCorrelations l = residualCorrelations(lagModel, {part}, 25);
        QVERIFY(l.crossCorrelation[0][0][2] > 0.99);
        QVERIFY(std::abs(l.crossCorrelation[0][0][1]) < 0.1);
        QVERIFY(l.crossCorrelationOutside(0, 0) >= 1);
    }

    void fittedModelsOnASession() {
        // A second-order linear plant (poles 0.9 ± 0.2j, Ts = 0.05 s), one input, one output.
        Session session = linearSession();
        FitRequest request;
        request.config.model = "ssm";
        request.config.modelParams = {{"order", 2}};
        const FitOutcome ssm = runFit(session, request, kwtest::coreLookup());
        QVERIFY2(ssm.model, ssm.reason.c_str());
        AnalysisSubject subject;
        subject.model = ssm.model.get();
        subject.scaling = &ssm.scaling;
        subject.inputs = session.inputs;
        subject.outputs = session.outputs;
        subject.samplePeriod = sessionSamplePeriod(session);
        subject.samplePeriodSource = "session";
        subject.session = &session;
        AnalysisRequest ask;
        ask.horizon = 8;
        const ModelAnalysis a = analyzeModel(subject, ask);
        QCOMPARE(a.samplePeriod, 0.05);
        QCOMPARE(a.order, Index(2));
        // The identified poles are the plant's (noise-free data).
        QVERIFY2(std::abs(a.modes[0].lambda - Complex(0.9, 0.2)) < 1e-4,
                 qPrintable(
                     QString("%1 %2").arg(a.modes[0].lambda.real()).arg(a.modes[0].lambda.imag())));
        QVERIFY(a.frequencyResponse);
        QCOMPARE(a.frequencyResponse->frequencies.back(), 10.0); // Nyquist of 0.05 s
        // The DC gain in physical units is the plant's C (I − A)⁻¹ B (deg per V).
        AnalysisRequest atDc = ask;
        atDc.frequencies = {0.0};
        const Complex dc = analyzeModel(subject, atDc).frequencyResponse->gain[0][0].front();
        QVERIFY2(std::abs(dc - plantDcGain()) < 1e-3 * plantDcGain(),
                 qPrintable(QString::number(dc.real())));
        QCOMPARE(a.partsRole, std::string("test"));
        QCOMPARE(a.horizon->horizons.size(), std::size_t(8));
        std::vector<Part> test = partsOf(session, PartRole::Test);
        for (Part& p : test)
            p = ssm.scaling.scalePart(p);
        QCOMPARE(*a.horizon->nrmse[0], *scoreAhead(*ssm.model, test, 1).nrmse);
        QVERIFY(std::abs(a.residuals->band - 2.58 / std::sqrt(double(a.residuals->samples))) <
                1e-15);

        FitRequest knmRequest;
        knmRequest.config.model = "nonlinear";
        knmRequest.config.basis = "monomial";
        knmRequest.config.basisParams = {{"degree", 2}};
        const FitOutcome knm = runFit(session, knmRequest, kwtest::coreLookup());
        QVERIFY2(knm.model, knm.reason.c_str());
        subject.model = knm.model.get();
        subject.scaling = &knm.scaling;
        const ModelAnalysis n = analyzeModel(subject, ask);
        QVERIFY(!n.hasStateMatrix);
        QVERIFY(n.note.find("no state matrix") != std::string::npos);
        const nlohmann::json j = toJson(n);
        QVERIFY(j["eigenvalues"].is_null() && j["frequency_response"].is_null());
        QVERIFY(j["horizon"].is_object()); // the horizon curve applies to every model
    }

private:
    static double plantDcGain() {
        // x+ = A x + B u, y = C x with A = [[0.9, -0.2], [0.2, 0.9]], B = [1; 0], C = [1 0].
        Matrix a(2, 2), b(2, 1), c(1, 2);
        a << 0.9, -0.2, 0.2, 0.9;
        b << 1.0, 0.0;
        c << 1.0, 0.0;
        return (c * (Matrix::Identity(2, 2) - a).inverse() * b)(0, 0);
    }

    static Session linearSession() {
        Matrix a(2, 2);
        a << 0.9, -0.2, 0.2, 0.9;
        const Index k = 1500;
        Session s;
        s.name = "linear";
        s.samplePeriod = 0.05;
        s.inputs = {Channel{"valve", "V"}};
        s.outputs = {Channel{"angle", "deg"}};
        Run run;
        run.name = "r";
        run.role = RunRole::Split;
        run.split = 1000;
        run.t = Vector::LinSpaced(k, 0.0, 0.05 * double(k - 1));
        run.u = Matrix(k, 1);
        run.y = Matrix(k, 1);
        run.aux = Matrix(k, 0);
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> level(-1.0, 1.0);
        Vector x = Vector::Zero(2);
        double u = 0.0;
        for (Index i = 0; i < k; ++i) {
            if (i % 7 == 0)
                u = level(rng);
            run.u(i, 0) = 2.0 + u;
            run.y(i, 0) = x(0);
            x = a * x + Vector::Unit(2, 0) * u;
        }
        s.runs.push_back(std::move(run));
        return s;
    }
};

QTEST_GUILESS_MAIN(ModelAnalysisTest)
#include "ModelAnalysisTest.moc"
