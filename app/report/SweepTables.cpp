#include "report/SweepTables.h"

#include "report/HealthTable.h"

#include <algorithm>
#include <cstdio>
#include <set>

namespace kw {

using koopman::FitStatus;
using koopman::SweepCell;
using koopman::SweepResult;

namespace {

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

std::string dimText(const std::optional<std::uint64_t>& v) {
    return v ? std::to_string(*v) : std::string("—");
}

std::string delaysText(int delays) { return "d = " + std::to_string(delays); }

std::string selectionNote(const SweepResult& r) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "each cell at its best degree ρ, chosen by the free-run NRMSE on the last "
                  "%.0f %% of every training part (METHOD.md §8)",
                  100.0 * r.request.validationFraction);
    return buf;
}

const koopman::PartSetScore& scoreOf(const SweepCell& c, bool prediction) {
    return prediction ? c.outcome.test : c.outcome.train;
}

/// "†" after the number of a cell fitted by the kernel route; nothing otherwise, so a sweep
/// without such cells has the tables it always had.
std::string routeMark(const SweepCell& c) {
    return c.outcome.route == koopman::FitRoute::Kernel ? " †" : "";
}

/// The caption's sentence naming every cell the kernel route computed; empty when none.
std::string kernelRouteNote(const SweepResult& r, int delays) {
    std::string cells;
    for (const auto& c : r.cells)
        if (c.delays == delays && c.outcome.route == koopman::FitRoute::Kernel)
            cells += (cells.empty() ? "" : ", ") + c.label();
    if (cells.empty())
        return {};
    return " † computed by the kernel route (the basis's closed-form kernel, the same "
           "minimum-norm solution without forming the features; docs/kernel-route.md): " +
           cells + ".";
}

} // namespace

std::string modelDisplayName(const std::string& id) {
    if (id == "linear") return "KLM";
    if (id == "bilinear") return "KBM";
    if (id == "nonlinear") return "KNM";
    if (id == "ssm") return "SSM";
    return id;
}

std::string nrmseText(const koopman::PartSetScore& score, FitStatus outcomeStatus) {
    if (outcomeStatus == FitStatus::Refused || outcomeStatus == FitStatus::Failed)
        return koopman::toString(outcomeStatus);
    if (score.status != FitStatus::Ok)
        return koopman::toString(score.status);
    return score.nrmse ? number(*score.nrmse) : std::string("n/a");
}

std::string improvementText(const std::optional<double>& v) {
    if (!v)
        return "—";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%+.1f %%", 100.0 * *v);
    return buf;
}

std::vector<std::string> koopmanModels(const SweepResult& r) {
    std::vector<std::string> out;
    for (const auto& c : r.cells)
        if (!c.baseline && std::find(out.begin(), out.end(), c.model) == out.end())
            out.push_back(c.model);
    return out;
}

std::vector<int> sweptDelays(const SweepResult& r) {
    std::set<int> d;
    for (const auto& c : r.cells)
        d.insert(c.delays);
    return {d.begin(), d.end()};
}

Table dimensionsTable(const SweepResult& r, int delays) {
    Table t;
    t.id = "Table 2/5 (" + delaysText(delays) + ")";
    t.caption = "Dimensions of the Koopman models: basis dimension N_h and lifted dimension N, "
                + selectionNote(r) + ".";
    t.header = {"basis"};
    const auto models = koopmanModels(r);
    for (const auto& m : models)
        for (const char* what : {" ρ", " N_h", " N"})
            t.header.push_back(modelDisplayName(m) + what);
    for (const auto& basis : r.request.bases) {
        std::vector<std::string> row{basis};
        for (const auto& m : models) {
            const SweepCell* c = r.bestOf(basis, m, delays);
            row.push_back(c ? std::to_string(c->degree) : "—");
            row.push_back(c ? dimText(c->outcome.dims.basisDim) : "—");
            row.push_back(c ? dimText(c->outcome.dims.liftedDim) : "—");
        }
        t.rows.push_back(std::move(row));
    }
    return t;
}

Table nrmseTable(const SweepResult& r, int delays, bool prediction) {
    Table t;
    t.id = std::string(prediction ? "Table 4/7" : "Table 3/6") + " (" + delaysText(delays) + ")";
    t.caption = std::string(prediction ? "Prediction NRMSE (free run on the test parts)"
                                       : "Modeling NRMSE (free run on the training parts)") +
                " and improvement over the SSM, (NRMSE_SSM − NRMSE)/NRMSE_SSM; " +
                selectionNote(r) + ". Several outputs combine as sqrt(Σ NRMSE_j²)." +
                kernelRouteNote(r, delays);
    t.header = {"basis"};
    const auto models = koopmanModels(r);
    for (const auto& m : models) {
        t.header.push_back(modelDisplayName(m) + " NRMSE");
        t.header.push_back(modelDisplayName(m) + " improvement");
    }
    for (const auto& basis : r.request.bases) {
        std::vector<std::string> row{basis};
        for (const auto& m : models) {
            const SweepCell* c = r.bestOf(basis, m, delays);
            if (!c) {
                row.insert(row.end(), {"no degree validated", "—"});
                continue;
            }
            const auto imp = r.improvementOf(*c);
            row.push_back(nrmseText(scoreOf(*c, prediction), c->outcome.status) + routeMark(*c));
            row.push_back(improvementText(prediction ? imp.test : imp.train));
        }
        t.rows.push_back(std::move(row));
    }
    if (const SweepCell* ssm = r.baselineFor(delays)) {
        std::string name = modelDisplayName(ssm->model);
        if (ssm->outcome.dims.order)
            name += " (n_x = " + std::to_string(*ssm->outcome.dims.order) + ")";
        std::vector<std::string> row{name, nrmseText(scoreOf(*ssm, prediction), ssm->outcome.status),
                                     "reference"};
        row.resize(t.header.size(), "");
        t.rows.push_back(std::move(row));
    }
    return t;
}

std::optional<Table> degreeTable(const SweepResult& r, int delays) {
    const auto& b = r.request.bases;
    const bool both = std::find(b.begin(), b.end(), "monomial") != b.end() &&
                      std::find(b.begin(), b.end(), "hermite") != b.end();
    const int lo = std::max(2, r.request.degreeFrom);
    const int hi = std::min(5, r.request.degreeTo);
    if (!both || lo > hi)
        return std::nullopt;
    Table t;
    t.id = "Table 8 (" + delaysText(delays) + ")";
    t.caption = "NRMSE over the degree ρ = " + std::to_string(lo) + "–" + std::to_string(hi) +
                ", monomial against Hermite basis (every degree, not only the best; * marks the "
                "selected degree).";
    t.header = {"model", "ρ", "monomial modeling", "hermite modeling", "monomial prediction",
                "hermite prediction"};
    const auto find = [&](const std::string& basis, const std::string& model, int degree) {
        for (const auto& c : r.cells)
            if (!c.baseline && c.basis == basis && c.model == model && c.degree == degree &&
                c.delays == delays)
                return &c;
        return static_cast<const SweepCell*>(nullptr);
    };
    for (const auto& m : koopmanModels(r))
        for (int rho = lo; rho <= hi; ++rho) {
            std::vector<std::string> row{modelDisplayName(m), std::to_string(rho)};
            for (bool prediction : {false, true})
                for (const char* basis : {"monomial", "hermite"}) {
                    const SweepCell* c = find(basis, m, rho);
                    row.push_back(c ? nrmseText(scoreOf(*c, prediction), c->outcome.status) +
                                          (c->best ? "*" : "")
                                    : "—");
                }
            t.rows.push_back(std::move(row));
        }
    return t;
}

std::vector<Table> sweepTables(const SweepResult& r) {
    std::vector<Table> out;
    const bool koopman = !koopmanModels(r).empty();
    for (int d : sweptDelays(r)) {
        if (koopman)
            out.push_back(dimensionsTable(r, d));
        out.push_back(nrmseTable(r, d, false));
        out.push_back(nrmseTable(r, d, true));
        if (auto t = degreeTable(r, d))
            out.push_back(std::move(*t));
    }
    if (auto t = healthTable(r))
        out.push_back(std::move(*t));
    return out;
}

} // namespace kw
