#include "serial/InputPolicy.h"

#include <algorithm>

namespace kw::serial {

ExcitationPolicy::ExcitationPolicy(std::optional<double> lo, std::optional<double> hi,
                                   double transition, std::uint64_t seed)
    : lo_(lo), hi_(hi), transition_(transition), seed_(seed) {}

void ExcitationPolicy::begin(const koopman::protocol::RigDescription& rig, std::size_t) {
    ts_ = rig.identity.samplePeriod;
    std::vector<double> lo, hi;
    for (const koopman::protocol::ChannelLine& ch : rig.inputs) {
        lo.push_back(lo_.value_or(ch.min));
        hi.push_back(hi_.value_or(ch.max));
    }
    excitation_.emplace(lo, hi, transition_, seed_);
    // As the virtual rigs' sessions write it: one number when every channel shares it.
    const auto levels = [](const std::vector<double>& v) {
        const bool same = std::all_of(v.begin(), v.end(), [&](double x) { return x == v[0]; });
        return same && !v.empty() ? nlohmann::json(v[0]) : nlohmann::json(v);
    };
    entry_ = {{"lo", levels(lo)},
              {"hi", levels(hi)},
              {"transition", transition_},
              {"seed", seed_}};
}

std::vector<double> ExcitationPolicy::at(std::uint64_t k) const {
    const koopman::Vector u = excitation_->at(static_cast<double>(k) * ts_);
    return {u.data(), u.data() + u.size()};
}

std::vector<double> ExcitationPolicy::first() {
    return at(0);
}

std::vector<double> ExcitationPolicy::next(std::uint64_t k,
                                           const koopman::protocol::SampleValues&) {
    return at(k + 1);
}

} // namespace kw::serial
