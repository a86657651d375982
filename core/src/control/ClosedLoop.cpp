#include "koopman/control/ClosedLoop.h"

#include "koopman/Error.h"
#include "koopman/data/RecordingStore.h"
#include "koopman/evaluation/Score.h"
#include "koopman/protocol/FrameWriter.h"

#include <algorithm>
#include <cmath>
#include <ctime>

namespace koopman {
namespace {

std::string utcNow() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
}

ChannelList channelsOf(const std::vector<RigChannel>& rigChannels) {
    ChannelList list;
    for (const RigChannel& c : rigChannels)
        list.push_back({c.name, c.unit});
    return list;
}

void requireSameNames(const ChannelList& model, const std::vector<RigChannel>& rig,
                      const char* kind, const std::string& rigName) {
    if (model.size() != rig.size())
        throw InputError("the model has " + std::to_string(model.size()) + " " + kind +
                         " channels, rig " + rigName + " has " + std::to_string(rig.size()));
    for (std::size_t i = 0; i < rig.size(); ++i)
        if (model[i].name != rig[i].name)
            throw InputError(std::string(kind) + " channel " + std::to_string(i + 1) +
                             ": the model's is '" + model[i].name + "', rig " + rigName +
                             "'s is '" + rig[i].name + "'");
}

/// The identity a virtual rig announces over the protocol (as a virtual rig served on a pty),
/// so a lock-step session says the same `recording.rig` as one recorded over a pty.
std::string rigLineOf(const Rig& rig) {
    protocol::RigIdentity id;
    id.proto = 1;
    id.name = rig.name() + "-virtual";
    id.samplePeriod = rig.samplePeriod();
    id.inputs = static_cast<int>(rig.inputs().size());
    id.pressures = static_cast<int>(rig.pressures().size());
    id.outputs = static_cast<int>(rig.outputs().size());
    return protocol::rigPayload(id);
}

double percentile(std::vector<double> sorted, double fraction) {
    if (sorted.empty())
        return 0.0;
    std::sort(sorted.begin(), sorted.end());
    // Nearest rank: the smallest value with at least `fraction` of the samples at or below it.
    const auto rank =
        static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(sorted.size())));
    return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

double median(std::vector<double> v) {
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t h = v.size() / 2;
    return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

std::vector<double> toStd(const Vector& v) {
    return {v.data(), v.data() + v.size()};
}

} // namespace

MpcSettings mpcSettingsFor(const SavedModel& saved, const Rig& rig, const ControlWeights& weights) {
    requireSameNames(saved.inputs, rig.inputs(), "input", rig.name());
    requireSameNames(saved.outputs, rig.outputs(), "output", rig.name());
    const double ts = saved.samplePeriod > 0.0 ? saved.samplePeriod : rig.samplePeriod();
    if (std::abs(ts - rig.samplePeriod()) > 1e-9 * rig.samplePeriod())
        throw InputError("the model was fitted at Ts = " + std::to_string(ts) + " s, rig " +
                         rig.name() + " samples at " + std::to_string(rig.samplePeriod()) + " s");
    const auto n = static_cast<int>(saved.outputs.size());
    const auto m = static_cast<int>(saved.inputs.size());
    MpcSettings s = defaultMpcSettings(n, m, weights.q, weights.r, weights.s);
    s.horizon = weights.horizon;
    s.algorithm = weights.algorithm;
    s.budgetSeconds = ts;
    Matrix lo(1, m), hi(1, m);
    for (int i = 0; i < m; ++i) {
        lo(0, i) = rig.inputs()[i].min;
        hi(0, i) = rig.inputs()[i].max;
    }
    s.uMin = saved.scaling.scaleInputs(lo).row(0).transpose();
    s.uMax = saved.scaling.scaleInputs(hi).row(0).transpose();
    return s;
}

ChannelList controlAuxChannels(const Rig& rig) {
    ChannelList aux = channelsOf(rig.pressures());
    for (const RigChannel& c : rig.outputs())
        aux.push_back({"ref_" + c.name, c.unit});
    return aux;
}

std::vector<std::optional<double>> trackingNrmsePerOutput(const Matrix& y, const Matrix& r,
                                                          Index first) {
    const Index count = std::max<Index>(0, y.rows() - first);
    if (count == 0)
        return std::vector<std::optional<double>>(static_cast<std::size_t>(y.cols()));
    // §7's NRMSE divides by the range of its first argument: the reference here.
    return nrmsePerOutput(r.bottomRows(count), y.bottomRows(count));
}

ControlOutcome runClosedLoop(Rig& rig, const SavedModel& saved, KoopmanMpc& mpc,
                             const Reference& reference, const ControlRunPlan& plan) {
    const LiftedPredictor& model = mpc.predictor();
    const Index n = model.c.rows(), m = model.b.cols(), d = model.embedding.delays;
    if (reference.values.cols() != n)
        throw InputError("the reference has " + std::to_string(reference.values.cols()) +
                         " outputs, the model " + std::to_string(n));
    if (reference.samples() < 1)
        throw InputError("the reference has no samples");
    const Index samples = plan.samples > 0 ? plan.samples : reference.samples();
    if (samples <= d)
        throw InputError("a control run needs more than d = " + std::to_string(d) + " samples");
    const int horizon = mpc.settings().horizon;

    RecordingSource source;
    source.rigName = rig.name();
    source.rigLine = rigLineOf(rig);
    source.description = rig.description() + " Closed-loop runs of koopman-cli control.";
    source.samplePeriod = rig.samplePeriod();
    source.inputs = channelsOf(rig.inputs());
    source.outputs = channelsOf(rig.outputs());
    source.aux = controlAuxChannels(rig);
    RecordingStore store(plan.session, plan.run, RunRole::Test, source, utcNow());
    const MpcSettings& settings = mpc.settings();
    nlohmann::json control = plan.details;
    control["horizon"] = horizon;
    control["q"] = toStd(settings.q);
    control["r"] = toStd(settings.r);
    control["s"] = toStd(settings.s);
    control["qp"] = toString(settings.algorithm);
    control["settle"] = plan.settle;
    store.annotate({{"kind", "control"}, {"control", control}});

    rig.reset(plan.seed);
    mpc.restart();
    Matrix y(samples, n), u(samples, m), yPhysical(samples, n), rPhysical(samples, n);
    Matrix rest(1, m);
    for (Index i = 0; i < m; ++i)
        rest(0, i) = rig.inputs()[static_cast<std::size_t>(i)].min;
    Vector previous = saved.scaling.scaleInputs(rest).row(0).transpose();
    std::vector<double> solveMs;
    ControlOutcome outcome;
    RecordingCounts counts;
    try {
        for (Index k = 0; k < samples; ++k) {
            const RigSample measured = rig.measure();
            yPhysical.row(k) = measured.outputs.transpose();
            y.row(k) = saved.scaling.scaleOutputs(yPhysical.row(k));
            Vector planned = previous;
            if (k >= d) {
                const Vector z = mpc.relift(y, u, k);
                const MpcDecision decision = mpc.decide(
                    z, saved.scaling.scaleOutputs(reference.preview(k, horizon)), previous);
                planned = decision.u;
                solveMs.push_back(1e3 * decision.solveSeconds);
                outcome.lateSolves += decision.late ? 1 : 0;
            }
            Matrix duties = saved.scaling.unscaleInputs(planned.transpose());
            // Unscaling may leave a bound by a rounding error; the rig would flag that as a
            // clamp, so the plan's own bounds are applied in the rig's units.
            for (Index i = 0; i < m; ++i)
                duties(0, i) = std::clamp(duties(0, i), rig.inputs()[std::size_t(i)].min,
                                          rig.inputs()[std::size_t(i)].max);
            const RigSample sample = rig.step(duties.row(0).transpose());
            u.row(k) = saved.scaling.scaleInputs(sample.duties.transpose());
            previous = u.row(k).transpose();
            rPhysical.row(k) = reference.at(k);
            std::vector<double> aux = toStd(sample.pressures);
            for (Index j = 0; j < n; ++j)
                aux.push_back(rPhysical(k, j));
            store.appendRow(sample.t, toStd(sample.duties), toStd(sample.outputs), aux);
            ++counts.received;
        }
    } catch (const std::exception& e) {
        rig.vent();
        store.finish(false, {}, counts, e.what());
        throw;
    }
    rig.vent();

    const double ts = rig.samplePeriod();
    const auto first = static_cast<Index>(std::ceil(plan.settle / ts - 1e-9));
    outcome.samples = samples;
    outcome.scored = std::max<Index>(0, samples - first);
    outcome.perOutput = trackingNrmsePerOutput(yPhysical, rPhysical, std::max<Index>(first, 0));
    const bool allScored = std::all_of(outcome.perOutput.begin(), outcome.perOutput.end(),
                                       [](const std::optional<double>& v) { return bool(v); });
    outcome.trackingNrmse = allScored ? combinedNrmse(outcome.perOutput) : std::nullopt;
    outcome.solves = static_cast<Index>(solveMs.size());
    outcome.medianMs = median(solveMs);
    outcome.p99Ms = percentile(solveMs, 0.99);
    outcome.maxMs = solveMs.empty() ? 0.0 : *std::max_element(solveMs.begin(), solveMs.end());
    outcome.runFile = store.csvPath();

    nlohmann::json results = control;
    results["tracking_nrmse"] =
        outcome.trackingNrmse ? nlohmann::json(*outcome.trackingNrmse) : nlohmann::json();
    results["late_solves"] = outcome.lateSolves;
    store.annotate({{"control", results}});
    store.finish(true, {}, counts);
    return outcome;
}

} // namespace koopman
