#include "koopman/analysis/PredictionDiagnostics.h"

#include "koopman/Error.h"

#include <cmath>

namespace koopman {

HorizonCurve horizonCurve(const Model& model, const std::vector<Part>& scaledParts, int maxHorizon,
                          CancelFlag cancel) {
    if (maxHorizon < 1)
        throw InputError("horizon: expected an integer >= 1, got " + std::to_string(maxHorizon));
    HorizonCurve curve;
    for (int h = 1; h <= maxHorizon; ++h) {
        if (cancel && cancel->load())
            throw CancelledError("cancelled");
        const PartSetScore s = scoreAhead(model, scaledParts, h);
        curve.horizons.push_back(h);
        curve.status.push_back(s.status);
        curve.nrmse.push_back(s.nrmse);
        curve.perOutput.push_back(s.perOutput);
    }
    return curve;
}

namespace {

/// One part's residual window: residuals and inputs on the rows scored, means not yet removed.
struct Window {
    Matrix e; ///< R x n
    Matrix u; ///< R x m
};

int countOutside(const std::vector<double>& r, std::size_t firstLag, double band) {
    int count = 0;
    for (std::size_t l = firstLag; l < r.size(); ++l)
        if (std::abs(r[l]) > band)
            ++count;
    return count;
}

} // namespace

int ResidualCorrelations::autocorrelationOutside(std::size_t output) const {
    return countOutside(autocorrelation.at(output), 1, band);
}

int ResidualCorrelations::crossCorrelationOutside(std::size_t output, std::size_t input) const {
    return countOutside(crossCorrelation.at(output).at(input), 0, band);
}

ResidualCorrelations residualCorrelations(const Model& model, const std::vector<Part>& scaledParts,
                                          int maxLag) {
    if (maxLag < 0)
        throw InputError("residuals: expected a maximum lag >= 0, got " + std::to_string(maxLag));
    ResidualCorrelations out;
    out.maxLag = maxLag;
    const Index first = model.config().delays + 1;
    std::vector<Window> windows;
    Index n = 0, m = 0;
    for (const Part& part : scaledParts) {
        n = part.y.cols();
        m = part.u.cols();
        const Index rows = part.samples() - first;
        if (rows <= 0)
            continue;
        const Trajectory t = model.predictAhead(part, 1);
        const Matrix e = part.y.bottomRows(rows) - t.y.bottomRows(rows);
        if (t.diverged || !e.allFinite()) {
            ++out.skippedParts;
            continue;
        }
        windows.push_back({e, part.u.bottomRows(rows)});
        out.samples += rows;
    }
    if (out.samples == 0)
        throw InputError("residuals: no part has a one-step residual (each needs more than " +
                         std::to_string(first) + " samples and a finite prediction)");
    // Pooled means, removed from every window.
    RowVector eMean = RowVector::Zero(n), uMean = RowVector::Zero(m);
    for (const Window& w : windows) {
        eMean += w.e.colwise().sum();
        uMean += w.u.colwise().sum();
    }
    eMean /= double(out.samples);
    uMean /= double(out.samples);
    for (Window& w : windows) {
        w.e.rowwise() -= eMean;
        w.u.rowwise() -= uMean;
    }
    Vector eEnergy = Vector::Zero(n), uEnergy = Vector::Zero(m);
    for (const Window& w : windows) {
        eEnergy += w.e.colwise().squaredNorm().transpose();
        uEnergy += w.u.colwise().squaredNorm().transpose();
    }
    const auto lags = std::size_t(maxLag) + 1;
    out.autocorrelation.assign(std::size_t(n), std::vector<double>(lags, 0.0));
    out.crossCorrelation.assign(
        std::size_t(n),
        std::vector<std::vector<double>>(std::size_t(m), std::vector<double>(lags, 0.0)));
    for (const Window& w : windows) {
        const Index rows = w.e.rows();
        for (Index l = 0; l <= maxLag && l < rows; ++l) {
            const Index len = rows - l;
            for (Index j = 0; j < n; ++j) {
                out.autocorrelation[std::size_t(j)][std::size_t(l)] +=
                    w.e.col(j).tail(len).dot(w.e.col(j).head(len));
                for (Index i = 0; i < m; ++i)
                    out.crossCorrelation[std::size_t(j)][std::size_t(i)][std::size_t(l)] +=
                        w.e.col(j).tail(len).dot(w.u.col(i).head(len));
            }
        }
    }
    for (Index j = 0; j < n; ++j)
        for (std::size_t l = 0; l < lags; ++l) {
            auto& r = out.autocorrelation[std::size_t(j)][l];
            r = eEnergy(j) > 0.0 ? r / eEnergy(j) : 0.0;
            for (Index i = 0; i < m; ++i) {
                auto& c = out.crossCorrelation[std::size_t(j)][std::size_t(i)][l];
                const double norm = std::sqrt(eEnergy(j) * uEnergy(i));
                c = norm > 0.0 ? c / norm : 0.0;
            }
        }
    out.band = 2.58 / std::sqrt(double(out.samples));
    return out;
}

} // namespace koopman
