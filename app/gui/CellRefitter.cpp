#include "gui/CellRefitter.h"

#include "gui/plots/TraceFigure.h"

#include <stdexcept>

namespace kw {

CellRefitter::CellRefitter(koopman::PluginLookup lookup, QObject* parent)
    : QObject(parent), lookup_(std::move(lookup)), slot_(this) {}

bool CellRefitter::needsRefit(const koopman::SweepCell& cell, const koopman::FitOutcome& shown) {
    // Refused and failed cells never had a model; a diverged one had, and its traces say
    // where it diverged.
    const bool ran = cell.outcome.status == koopman::FitStatus::Ok ||
                     cell.outcome.status == koopman::FitStatus::Diverged;
    return ran && !shown.model;
}

koopman::FitRequest CellRefitter::requestOf(const koopman::SweepCell& cell,
                                            const koopman::SweepRequest& sweep) {
    koopman::FitRequest r;
    r.config = cell.outcome.config;
    r.maxMemoryBytes = sweep.maxMemoryBytes;
    r.rate = sweep.rate;
    return r;
}

void CellRefitter::refit(std::vector<Request> requests) {
    if (requests.empty()) {
        slot_.cancel();
        return;
    }
    slot_.start(
        [this, requests = std::move(requests),
         lookup = lookup_](const JobContext& job) -> JobSlot::Delivery {
            auto refits = std::make_shared<std::vector<Refit>>();
            const int count = int(requests.size());
            for (int k = 0; k < count; ++k) {
                const Request& q = requests[std::size_t(k)];
                if (job.cancelled())
                    return {};
                const QString label = cellDisplayName(*q.cell);
                job.post([this, label, k, count] { emit refitting(label, k + 1, count); });
                const koopman::FitOutcome fitted = koopman::runFit(
                    *q.session, requestOf(*q.cell, q.sweep->request), lookup, nullptr, job.cancel);
                if (!fitted.model)
                    throw std::runtime_error(
                        QObject::tr("refitting %1: %2")
                            .arg(label, QString::fromStdString(fitted.reason.empty()
                                                                   ? koopman::toString(fitted.status)
                                                                   : fitted.reason))
                            .toStdString());
                // The row keeps the sweep's numbers; only the model (and the scaling it
                // runs in, the same training extremes) come from the refit.
                auto outcome = std::make_shared<koopman::FitOutcome>(q.cell->outcome);
                outcome->model = fitted.model;
                outcome->scaling = fitted.scaling;
                refits->push_back({q.sweep, q.cell, std::move(outcome)});
            }
            return [this, refits] { emit refitted(*refits); };
        },
        [this](quint64, const QString& message) { emit failed(message); });
}

} // namespace kw
