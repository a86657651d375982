#include "koopman/analysis/Modes.h"

#include "koopman/Error.h"
#include "koopman/models/Blas.h"

#include <algorithm>
#include <cmath>

namespace koopman {

std::vector<std::complex<double>> eigenvaluesByModulus(const Matrix& a) {
    if (a.rows() != a.cols())
        throw NumericalError("eigenvalues: the state matrix is " + std::to_string(a.rows()) +
                             " x " + std::to_string(a.cols()) + ", not square");
    std::vector<std::complex<double>> out;
    if (a.rows() == 0)
        return out;
    // LAPACK's DGEEV (blas::generalEigenvalues, as the stability check uses): Eigen's
    // EigenSolver is a large template to instantiate for the same numbers.
    if (!a.allFinite())
        throw NumericalError("eigenvalues: the " + std::to_string(a.rows()) + " x " +
                             std::to_string(a.rows()) + " state matrix holds a non-finite value");
    Eigen::VectorXcd values;
    if (!blas::generalEigenvalues(Matrix(a), values))
        throw NumericalError("eigenvalues: the QR iteration on the " + std::to_string(a.rows()) +
                             " x " + std::to_string(a.rows()) + " state matrix did not converge");
    out.assign(values.data(), values.data() + values.size());
    std::stable_sort(out.begin(), out.end(),
                     [](const std::complex<double>& x, const std::complex<double>& y) {
                         const double ax = std::abs(x), ay = std::abs(y);
                         if (ax != ay)
                             return ax > ay;
                         if (x.imag() != y.imag())
                             return x.imag() > y.imag();
                         return x.real() > y.real();
                     });
    return out;
}

Mode modeOf(std::complex<double> lambda, double samplePeriod) {
    if (!(samplePeriod > 0.0))
        throw InputError("modes: the sample time must be > 0, got " + std::to_string(samplePeriod));
    constexpr double twoPi = 2.0 * 3.14159265358979323846;
    Mode m;
    m.lambda = lambda;
    m.magnitude = std::abs(lambda);
    if (m.magnitude == 0.0) {
        // s = −∞: the mode dies in one step.
        m.dampingRatio = 1.0;
        m.timeConstant = 0.0;
        return m;
    }
    const std::complex<double> s = std::log(lambda) / samplePeriod;
    const double wn = std::abs(s);
    m.naturalFrequency = wn / twoPi;
    m.frequency = std::abs(s.imag()) / twoPi;
    if (wn > 0.0)
        m.dampingRatio = -s.real() / wn;
    if (s.real() != 0.0)
        m.timeConstant = -1.0 / s.real();
    return m;
}

double spectralRadius(const std::vector<std::complex<double>>& eigenvalues) {
    double r = 0.0;
    for (const auto& l : eigenvalues)
        r = std::max(r, std::abs(l));
    return r;
}

int modesOutsideUnitCircle(const std::vector<std::complex<double>>& eigenvalues, double tolerance) {
    return static_cast<int>(
        std::count_if(eigenvalues.begin(), eigenvalues.end(),
                      [&](const auto& l) { return std::abs(l) > 1.0 + tolerance; }));
}

} // namespace koopman
