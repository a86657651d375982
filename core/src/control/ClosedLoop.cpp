#include "koopman/control/ClosedLoop.h"

#include "koopman/Error.h"
#include "koopman/data/RecordingStore.h"
#include "koopman/evaluation/Score.h"
#include "koopman/protocol/FrameWriter.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

std::vector<double> toStd(const Vector& v) {
    return {v.data(), v.data() + v.size()};
}

} // namespace

MpcSettings mpcSettingsFor(const SavedModel& saved, const Rig& rig, const ControlWeights& weights) {
    return mpcSettingsFor(saved, rig.name(), rig.samplePeriod(), rig.inputs(), rig.outputs(),
                          weights);
}

MpcSettings mpcSettingsFor(const SavedModel& saved, const std::string& rigName, double rigTs,
                           const std::vector<RigChannel>& inputs,
                           const std::vector<RigChannel>& outputs, const ControlWeights& weights) {
    requireSameNames(saved.inputs, inputs, "input", rigName);
    requireSameNames(saved.outputs, outputs, "output", rigName);
    const double ts = saved.samplePeriod > 0.0 ? saved.samplePeriod : rigTs;
    if (std::abs(ts - rigTs) > 1e-9 * rigTs)
        throw InputError("the model was fitted at Ts = " + std::to_string(ts) + " s, rig " +
                         rigName + " samples at " + std::to_string(rigTs) + " s");
    const auto n = static_cast<int>(saved.outputs.size());
    const auto m = static_cast<int>(saved.inputs.size());
    MpcSettings s = defaultMpcSettings(n, m, weights.q, weights.r, weights.s);
    s.horizon = weights.horizon;
    s.algorithm = weights.algorithm.value_or(saved.modelId == "bilinear" ? QpAlgorithm::DenseIpm
                                                                         : QpAlgorithm::QuickQp);
    s.budgetSeconds = ts;
    Matrix lo(1, m), hi(1, m);
    for (int i = 0; i < m; ++i) {
        lo(0, i) = inputs[std::size_t(i)].min;
        hi(0, i) = inputs[std::size_t(i)].max;
    }
    s.uMin = saved.scaling.scaleInputs(lo).row(0).transpose();
    s.uMax = saved.scaling.scaleInputs(hi).row(0).transpose();
    if (!weights.outputMin.empty() || !weights.outputMax.empty()) {
        const double inf = std::numeric_limits<double>::infinity();
        s.yMin = Vector::Constant(n, -inf);
        s.yMax = Vector::Constant(n, inf);
        for (const auto* side : {&weights.outputMin, &weights.outputMax})
            if (!side->empty() && side->size() != std::size_t(n))
                throw InputError("output bounds: " + std::to_string(side->size()) +
                                 " values for the model's " + std::to_string(n) + " outputs");
        for (int j = 0; j < n; ++j) {
            const ChannelScale& c = saved.scaling.outputs()[std::size_t(j)];
            // −inf as a minimum and +inf as a maximum are "none"; the other way round is a
            // bound no output can meet.
            const double lo = weights.outputMin.empty() ? -inf : weights.outputMin[std::size_t(j)];
            const double hi = weights.outputMax.empty() ? inf : weights.outputMax[std::size_t(j)];
            const double low = lo == inf ? -inf : lo;
            if (!(low <= hi))
                throw InputError("output bounds of '" + saved.outputs[std::size_t(j)].name +
                                 "': min " + std::to_string(lo) + " is above max " +
                                 std::to_string(hi));
            s.yMin(j) = std::isfinite(low) ? (low - c.center) / c.half : -inf;
            s.yMax(j) = std::isfinite(hi) ? (hi - c.center) / c.half : inf;
        }
        // QuickQP takes box constraints only; the run's entry names the solver that ran.
        if (s.algorithm == QpAlgorithm::QuickQp)
            s.algorithm = QpAlgorithm::DenseIpm;
    }
    return s;
}

ChannelList controlAuxChannels(const Rig& rig) {
    ChannelList aux = channelsOf(rig.pressures());
    for (const RigChannel& c : rig.outputs())
        aux.push_back({"ref_" + c.name, c.unit});
    return aux;
}

ControlOutcome runClosedLoop(Rig& rig, const SavedModel& saved, KoopmanMpc& mpc,
                             const Reference& reference, const ControlRunPlan& plan) {
    const Index n = mpc.predictor().c.rows();
    const Index samples = plan.samples > 0 ? plan.samples : reference.samples();
    ControlLoop loop(saved, mpc, reference, rig.inputs(), samples);

    RecordingSource source;
    source.rigName = rig.name();
    source.rigLine = rigLineOf(rig);
    source.description = rig.description() + " Closed-loop runs of koopman-cli control.";
    source.samplePeriod = rig.samplePeriod();
    source.inputs = channelsOf(rig.inputs());
    source.outputs = channelsOf(rig.outputs());
    source.aux = controlAuxChannels(rig);
    RecordingStore store(plan.session, plan.run, RunRole::Test, source, utcNow());
    store.annotate({{"kind", "control"}, {"control", loop.entry(plan.details, plan.settle)}});

    rig.reset(plan.seed);
    RecordingCounts counts;
    try {
        for (Index k = 0; k < samples; ++k) {
            const RigSample measured = rig.measure();
            const RigSample sample = rig.step(loop.decideAt(k, measured.outputs));
            loop.applied(k, sample.duties);
            std::vector<double> aux = toStd(sample.pressures);
            const Vector r = loop.referenceAt(k);
            for (Index j = 0; j < n; ++j)
                aux.push_back(r(j));
            store.appendRow(sample.t, toStd(sample.duties), toStd(sample.outputs), aux);
            ++counts.received;
        }
    } catch (const std::exception& e) {
        rig.vent();
        store.finish(false, {}, counts, e.what());
        throw;
    }
    rig.vent();

    ControlOutcome outcome = loop.outcome(plan.settle, rig.samplePeriod());
    outcome.runFile = store.csvPath();
    store.annotate({{"control", loop.entry(plan.details, plan.settle, &outcome)}});
    store.finish(true, {}, counts);
    return outcome;
}

} // namespace koopman
