#include "koopman/evaluation/Traces.h"

#include "koopman/Error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace koopman {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void appendSeparator(OutputTraces& out, double time) {
    out.separators.push_back(out.time.size());
    out.time.push_back(time);
    for (std::size_t j = 0; j < out.measured.size(); ++j) {
        out.measured[j].push_back(kNaN);
        out.predicted[j].push_back(kNaN);
    }
}

} // namespace

OutputTraces simulateTraces(const Model& model, const Scaling& scaling,
                            const std::vector<Part>& parts, double samplePeriod) {
    OutputTraces out;
    const double ts = samplePeriod > 0.0 ? samplePeriod : 1.0;
    const std::size_t n = parts.empty() ? 0 : std::size_t(parts.front().y.cols());
    std::size_t rows = 0;
    for (const Part& part : parts)
        rows += std::size_t(part.samples()) + 1;
    out.time.reserve(rows);
    out.measured.assign(n, {});
    out.predicted.assign(n, {});
    for (std::size_t j = 0; j < n; ++j) {
        out.measured[j].reserve(rows);
        out.predicted[j].reserve(rows);
    }
    double offset = 0.0;
    bool first = true;
    for (const Part& part : parts) {
        if (part.samples() == 0)
            continue;
        const Trajectory trajectory = model.simulate(scaling.scalePart(part));
        const Matrix predicted = scaling.unscaleOutputs(trajectory.y);
        if (!first)
            appendSeparator(out, offset - ts / 2);
        first = false;
        const Index stop =
            trajectory.diverged ? std::max<Index>(trajectory.divergedAt, 0) : part.samples();
        const std::size_t partStart = out.time.size();
        const double shift = offset - part.t(0);
        for (Index k = 0; k < part.samples(); ++k) {
            out.time.push_back(part.t(k) + shift);
            const bool predictedRow = k >= trajectory.first && k < stop;
            for (std::size_t j = 0; j < n; ++j) {
                out.measured[j].push_back(part.y(k, Index(j)));
                const double v = predictedRow ? predicted(k, Index(j)) : kNaN;
                out.predicted[j].push_back(std::isfinite(v) ? v : kNaN);
            }
        }
        if (trajectory.diverged && !out.diverged) {
            out.diverged = true;
            out.divergedAt = partStart + std::size_t(std::min<Index>(stop, part.samples() - 1));
            out.divergedAtTime = out.time[*out.divergedAt];
        }
        offset = part.t(part.samples() - 1) + shift + ts;
    }
    return out;
}

OutputTraces simulateTraces(const Model& model, const Scaling& scaling, const Session& session,
                            PartRole role) {
    const std::vector<Part> parts = partsOf(session, role);
    if (parts.empty())
        throw InputError("traces: session '" + session.name + "' has no " +
                         (role == PartRole::Test ? "test" : "training") + " part");
    return simulateTraces(model, scaling, parts, session.samplePeriod);
}

} // namespace koopman
