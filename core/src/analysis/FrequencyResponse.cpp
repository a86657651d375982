#include "koopman/analysis/FrequencyResponse.h"

#include "koopman/Error.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <string>

namespace koopman {

namespace {

using Complex = std::complex<double>;
using ComplexMatrix = Eigen::MatrixXcd;
constexpr double kPi = 3.14159265358979323846;

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

/// Solves (zI − H) X = rhs in place for upper Hessenberg H: Gaussian elimination with
/// partial pivoting between neighbouring rows (the only nonzero below the diagonal), then
/// back substitution. False when zI − H is singular.
bool solveShiftedHessenberg(const Matrix& h, Complex z, ComplexMatrix& rhs) {
    const Index n = h.rows();
    ComplexMatrix m = -h.cast<Complex>();
    m.diagonal().array() += z;
    for (Index k = 0; k + 1 < n; ++k) {
        if (std::abs(m(k + 1, k)) > std::abs(m(k, k))) {
            m.row(k).tail(n - k).swap(m.row(k + 1).tail(n - k));
            rhs.row(k).swap(rhs.row(k + 1));
        }
        if (m(k, k) == Complex(0.0))
            return false;
        const Complex l = m(k + 1, k) / m(k, k);
        if (l != Complex(0.0)) {
            m.row(k + 1).tail(n - k) -= l * m.row(k).tail(n - k);
            rhs.row(k + 1) -= l * rhs.row(k);
        }
    }
    for (Index k = n - 1; k >= 0; k -= 1) {
        if (m(k, k) == Complex(0.0))
            return false;
        if (k + 1 < n)
            rhs.row(k) -= m.row(k).tail(n - k - 1) * rhs.bottomRows(n - k - 1);
        rhs.row(k) /= m(k, k);
    }
    return true;
}

} // namespace

std::vector<double> logFrequencyGrid(double lo, double hi, int n) {
    if (!(lo > 0.0) || !std::isfinite(lo) || !std::isfinite(hi) || !(hi >= lo))
        throw InputError("frequency range: expected 0 < LO <= HI, got LO = " + number(lo) +
                         ", HI = " + number(hi));
    if (n < 1)
        throw InputError("frequency range: expected N >= 1 points, got " + std::to_string(n));
    std::vector<double> f(static_cast<std::size_t>(n));
    const double a = std::log10(lo), b = std::log10(hi);
    for (int i = 0; i < n; ++i)
        f[static_cast<std::size_t>(i)] = n == 1 ? lo : std::pow(10.0, a + (b - a) * i / (n - 1));
    if (n > 1)
        f.back() = hi; // exactly HI (Nyquist), not 10^log10(HI)
    return f;
}

std::vector<double> defaultFrequencyGrid(double samplePeriod) {
    const double nyquist = 0.5 / samplePeriod;
    return logFrequencyGrid(nyquist / 1000.0, nyquist, 200);
}

FrequencyResponse frequencyResponse(const Matrix& A, const Matrix& B, const Matrix& C,
                                    const Matrix& D, const std::vector<double>& frequencies,
                                    double samplePeriod) {
    const Index n = A.rows(), m = B.cols(), p = C.rows();
    if (A.cols() != n || B.rows() != n || C.cols() != n || D.rows() != p || D.cols() != m)
        throw NumericalError("frequency response: A " + std::to_string(A.rows()) + "x" +
                             std::to_string(A.cols()) + ", B " + std::to_string(B.rows()) + "x" +
                             std::to_string(B.cols()) + ", C " + std::to_string(C.rows()) + "x" +
                             std::to_string(C.cols()) + " and D " + std::to_string(D.rows()) + "x" +
                             std::to_string(D.cols()) + " do not fit together");
    FrequencyResponse out;
    out.frequencies = frequencies;
    out.gain.assign(static_cast<std::size_t>(p),
                    std::vector<std::vector<Complex>>(static_cast<std::size_t>(m),
                                                      std::vector<Complex>(frequencies.size())));
    Matrix h = A, qtB = B, cQ = C;
    if (n > 0) {
        Eigen::HessenbergDecomposition<Matrix> hessenberg(A);
        h = hessenberg.matrixH();
        const Matrix q = hessenberg.matrixQ();
        qtB = q.transpose() * B;
        cQ = C * q;
    }
    const ComplexMatrix cQc = cQ.cast<Complex>();
    const double inf = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < frequencies.size(); ++f) {
        const Complex z = std::polar(1.0, 2.0 * kPi * frequencies[f] * samplePeriod);
        ComplexMatrix x = qtB.cast<Complex>();
        ComplexMatrix g;
        if (n == 0 || solveShiftedHessenberg(h, z, x))
            g = (n == 0 ? ComplexMatrix::Zero(p, m) : ComplexMatrix(cQc * x)) + D.cast<Complex>();
        else
            g = ComplexMatrix::Constant(p, m, Complex(inf, inf));
        for (Index j = 0; j < p; ++j)
            for (Index i = 0; i < m; ++i)
                out.gain[std::size_t(j)][std::size_t(i)][f] = g(j, i);
    }
    return out;
}

FrequencyResponse inPhysicalUnits(FrequencyResponse scaled, const Scaling& scaling) {
    const auto& ins = scaling.inputs();
    const auto& outs = scaling.outputs();
    if (scaled.gain.size() != outs.size() ||
        (!scaled.gain.empty() && scaled.gain.front().size() != ins.size()))
        throw InputError("frequency response: the scaling has " + std::to_string(ins.size()) +
                         " inputs and " + std::to_string(outs.size()) + " outputs, the model " +
                         std::to_string(scaled.gain.empty() ? 0 : scaled.gain.front().size()) +
                         " and " + std::to_string(scaled.gain.size()));
    for (std::size_t j = 0; j < outs.size(); ++j)
        for (std::size_t i = 0; i < ins.size(); ++i)
            for (Complex& g : scaled.gain[j][i])
                g *= outs[j].half / ins[i].half;
    return scaled;
}

double magnitudeDb(std::complex<double> g) {
    return 20.0 * std::log10(std::abs(g));
}

double phaseDegrees(std::complex<double> g) {
    return std::arg(g) * 180.0 / kPi;
}

std::vector<double> unwrappedPhaseDegrees(const std::vector<std::complex<double>>& g) {
    std::vector<double> out;
    out.reserve(g.size());
    for (const Complex& v : g) {
        double p = phaseDegrees(v);
        if (!out.empty() && std::isfinite(p) && std::isfinite(out.back()))
            p -= 360.0 * std::round((p - out.back()) / 360.0);
        out.push_back(p);
    }
    return out;
}

} // namespace koopman
