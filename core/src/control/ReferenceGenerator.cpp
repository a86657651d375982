#include "koopman/control/ReferenceGenerator.h"

#include "koopman/Error.h"
#include "koopman/data/SafeInput.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace koopman {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string number(double v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.6g", v);
    return text;
}

/// The fractional part of (i + 1)·√p_j: a Kronecker sequence, one irrational per output, so
/// step levels are spread over the range without clustering, the same on every platform
/// (unlike std::uniform_real_distribution, whose output the standard leaves open).
double kronecker(std::uint64_t i, int output) {
    static const int primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37};
    const double alpha = std::sqrt(double(primes[output % 12])) + double(output / 12) * 0.5;
    const double x = double(i + 1) * alpha;
    return x - std::floor(x);
}

void requirePositive(double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v))
        throw InputError(std::string("reference: ") + what + " must be a positive number of "
                         "seconds, not " + number(v));
}

/// The shape's value for output j at time τ after the settle time, before clipping.
double shapeValue(const ReferenceRequest& q, int j, int outputs, double tau, double c,
                  double a) {
    const double w = 2.0 * kPi * tau / q.period;
    switch (q.shape) {
    case ReferenceShape::Steps: {
        const auto level = static_cast<std::uint64_t>(std::floor(tau / q.hold));
        return c + a * (2.0 * kronecker(level + q.seed, j) - 1.0);
    }
    case ReferenceShape::Sine:
        // Outputs a turn apart from one another, so that several move at once but not alike.
        return c + a * std::sin(w + 2.0 * kPi * j / outputs);
    case ReferenceShape::Circle:
        if (j == q.planeX)
            return c + a * std::cos(w);
        return j == q.planeY ? c + a * std::sin(w) : c;
    case ReferenceShape::FigureEight:
        if (j == q.planeX)
            return c + a * std::sin(w);
        return j == q.planeY ? c + a * std::sin(2.0 * w) : c;
    }
    return c;
}

} // namespace

ReferenceShape referenceShapeFromString(const std::string& name) {
    if (name == "steps")
        return ReferenceShape::Steps;
    if (name == "sine")
        return ReferenceShape::Sine;
    if (name == "circle")
        return ReferenceShape::Circle;
    if (name == "figure8")
        return ReferenceShape::FigureEight;
    throw InputError("reference: unknown shape '" + printable(name) +
                     "' (steps, sine, circle, figure8)");
}

GeneratedReference generateReference(const ReferenceRequest& q, const ChannelList& outputs,
                                     const std::vector<ChannelScale>& range) {
    const int n = static_cast<int>(outputs.size());
    if (n == 0 || range.size() != outputs.size())
        throw InputError("reference: the model's outputs and its training range disagree");
    requirePositive(q.ts, "Ts");
    requirePositive(q.duration, "the duration");
    requirePositive(q.period, "the period");
    requirePositive(q.hold, "the step hold");
    if (!(q.settle >= 0.0) || !std::isfinite(q.settle))
        throw InputError("reference: the settle time must be 0 s or more, not " +
                         number(q.settle));
    if (!(q.fraction > 0.0) || !std::isfinite(q.fraction))
        throw InputError("reference: the fraction of the training range must be positive, not " +
                         number(q.fraction));
    for (const auto* v : {&q.center, &q.amplitude})
        if (!v->empty() && v->size() != outputs.size())
            throw InputError("reference: " + std::string(v == &q.center ? "centre" : "amplitude") +
                             " has " + std::to_string(v->size()) + " values for " +
                             std::to_string(n) + " outputs");
    const bool planar = q.shape == ReferenceShape::Circle || q.shape == ReferenceShape::FigureEight;
    if (planar && (n < 2 || q.planeX == q.planeY || q.planeX < 0 || q.planeY < 0 ||
                   q.planeX >= n || q.planeY >= n))
        throw InputError(std::string("reference: a ") +
                         (q.shape == ReferenceShape::Circle ? "circle" : "figure-eight") +
                         " needs two different outputs of the model's " + std::to_string(n));
    const double samples = std::round((q.settle + q.duration) / q.ts);
    if (samples > 1e7)
        throw InputError("reference: " + number(samples) + " samples at Ts = " + number(q.ts) +
                         " s; at most 10,000,000");

    GeneratedReference out;
    Matrix& r = out.reference.values;
    r.resize(static_cast<Index>(samples), n);
    for (int j = 0; j < n; ++j) {
        const double lo = range[j].center - range[j].half;
        const double hi = range[j].center + range[j].half;
        const double c = q.center.empty() ? range[j].center : q.center[j];
        const double a = q.amplitude.empty() ? q.fraction * range[j].half : q.amplitude[j];
        Index outside = 0, first = -1;
        double worst = 0.0, worstValue = 0.0;
        for (Index k = 0; k < r.rows(); ++k) {
            const double tau = std::max(double(k) * q.ts - q.settle, 0.0);
            double v = shapeValue(q, j, n, tau, c, a);
            const double beyond = v < lo ? lo - v : v > hi ? v - hi : 0.0;
            if (beyond > 0.0) {
                ++outside;
                if (first < 0)
                    first = k;
                if (beyond > worst) {
                    worst = beyond;
                    worstValue = v;
                }
                if (q.clip)
                    v = std::clamp(v, lo, hi);
            }
            r(k, j) = v;
        }
        if (outside > 0)
            out.warnings.push_back(
                "output '" + outputs[j].name + "' leaves the range the training data covered (" +
                number(lo) + " … " + number(hi) + ") at t = " + number(double(first) * q.ts) +
                " s: " + std::to_string(outside) + " of " + std::to_string(r.rows()) +
                " samples, up to " + number(worstValue) + "; " +
                (q.clip ? "clipped to the range" : "kept as asked: the model was not fitted there"));
    }
    return out;
}

void writeReferenceCsv(const std::filesystem::path& file, const Reference& reference,
                       const ChannelList& outputs, double ts) {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    const auto fail = [&] {
        throw InputError(printable(file.generic_string()) + ": can not be written (" +
                         std::strerror(errno) + ")");
    };
    if (!out)
        fail();
    out << 't';
    for (const Channel& c : outputs)
        out << ',' << c.name;
    out << '\n';
    char text[40];
    for (Index k = 0; k < reference.values.rows(); ++k) {
        // Ten digits, as the shipped references: far below a sensor's resolution, and a
        // file a user can read (0.3, not 0.30000000000000004).
        std::snprintf(text, sizeof text, "%.10g", double(k) * ts);
        out << text;
        for (Index j = 0; j < reference.values.cols(); ++j) {
            std::snprintf(text, sizeof text, ",%.10g", reference.values(k, j));
            out << text;
        }
        out << '\n';
    }
    out.flush();
    if (!out)
        fail();
}

} // namespace koopman
