#include "serial/MpcInputPolicy.h"

#include "koopman/Error.h"

namespace kw::serial {
namespace {

std::vector<koopman::RigChannel>
rigChannels(const std::vector<koopman::protocol::ChannelLine>& lines) {
    std::vector<koopman::RigChannel> channels;
    for (const koopman::protocol::ChannelLine& l : lines)
        channels.push_back({l.name, l.unit, l.min, l.max});
    return channels;
}

std::vector<double> toStd(const koopman::Vector& v) {
    return {v.data(), v.data() + v.size()};
}

koopman::Vector toVector(const std::vector<double>& v) {
    return Eigen::Map<const koopman::Vector>(v.data(), static_cast<koopman::Index>(v.size()));
}

} // namespace

MpcInputPolicy::MpcInputPolicy(MpcRunSpec spec) : spec_(std::move(spec)) {}

MpcInputPolicy::~MpcInputPolicy() = default;

void MpcInputPolicy::begin(const koopman::protocol::RigDescription& rig,
                           std::size_t plannedSamples) {
    ts_ = rig.identity.samplePeriod;
    const std::vector<koopman::RigChannel> inputs = rigChannels(rig.inputs);
    const std::vector<koopman::RigChannel> outputs = rigChannels(rig.outputs);
    koopman::MpcSettings settings = koopman::mpcSettingsFor(spec_.model, rig.identity.name, ts_,
                                                            inputs, outputs, spec_.weights);
    settings.budgetSeconds = spec_.budgetFraction * ts_;
    mpc_ = std::make_unique<koopman::KoopmanMpc>(koopman::liftedPredictorOf(spec_.model),
                                                 settings);
    loop_ = std::make_unique<koopman::ControlLoop>(spec_.model, *mpc_, spec_.reference, inputs,
                                                   static_cast<koopman::Index>(plannedSamples));
    refChannels_.clear();
    for (const koopman::RigChannel& c : outputs)
        refChannels_.push_back({"ref_" + c.name, c.unit});
}

std::vector<double> MpcInputPolicy::first() {
    return toStd(loop_->restDuties());
}

void MpcInputPolicy::recorded(std::uint64_t k, const koopman::protocol::SampleValues& sample) {
    loop_->record(static_cast<koopman::Index>(k), toVector(sample.outputs),
                  toVector(sample.duties));
}

std::vector<double> MpcInputPolicy::next(std::uint64_t k, const koopman::protocol::SampleValues&) {
    const koopman::Index at = static_cast<koopman::Index>(k);
    std::vector<double> duties = toStd(loop_->decideNext(at));
    // The Recorder sends U k+1 when this returns, so the rollout (N_p model steps, far less
    // than the solve) is paid only with a listener; a held input made no new plan.
    if (planListener_)
        if (koopman::PlannedOutputs planned = loop_->plannedOutputs(); planned.first == at + 1)
            planListener_(planned);
    return duties;
}

std::vector<double> MpcInputPolicy::extraAuxAt(std::uint64_t k) const {
    return toStd(loop_->referenceAt(static_cast<koopman::Index>(k)));
}

nlohmann::json MpcInputPolicy::annotation(bool finished) const {
    if (!loop_)
        return nlohmann::json::object();
    if (!finished)
        return {{"kind", "control"}, {"control", loop_->entry(spec_.details, spec_.settle)}};
    const koopman::ControlOutcome o = outcome();
    return {{"kind", "control"}, {"control", loop_->entry(spec_.details, spec_.settle, &o)}};
}

koopman::ControlOutcome MpcInputPolicy::outcome() const {
    if (!loop_)
        return {};
    return loop_->outcome(spec_.settle, ts_);
}

} // namespace kw::serial
