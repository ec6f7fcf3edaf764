// SPDX-License-Identifier: MIT
#include "livgm/sync/edge_faults.hpp"

namespace livgm::sync {

namespace {
constexpr int64_t kBounceNs = 30'000;
}

EdgeFaults::EdgeFaults(const core::SyncDescription::FakeFaults& rates, int64_t periodNs)
    : rates_(rates), periodNs_(periodNs), random_(rates.seed) {}

std::vector<core::TriggerEvent> EdgeFaults::apply(const core::TriggerEvent& edge) {
    // Every draw is made for every edge, so one fault's rate does not shift the others' draws.
    std::uniform_real_distribution<double> u(0, 1);
    const bool spurious = u(random_) < rates_.spuriousEdges;
    const double spuriousAt = 0.2 + 0.6 * u(random_);
    const bool lost = u(random_) < rates_.lostEdges;
    const bool duplicated = u(random_) < rates_.duplicatedEdges;

    std::vector<core::TriggerEvent> out;
    const auto give = [&](core::TriggerEvent e, uint32_t extra) {
        e.sequence = edge.sequence + inserted_ + extra;
        out.push_back(std::move(e));
    };
    if (spurious) {
        core::TriggerEvent noise = edge;
        const int64_t at = edge.header.stamp.nanoseconds() - static_cast<int64_t>(spuriousAt * periodNs_);
        noise.header.stamp = core::Stamp::fromNanoseconds(at);  // received now, with the real one
        noise.rawTimeNs = at;
        give(noise, 0);
        ++inserted_, ++counts_.spurious;
    }
    if (lost) {
        ++counts_.lost;
        return out;
    }
    give(edge, 0);
    if (duplicated) {
        core::TriggerEvent bounce = edge;
        const int64_t at = edge.header.stamp.nanoseconds() + kBounceNs;
        bounce.header.stamp = core::Stamp::fromNanoseconds(at);
        give(bounce, 1);
        ++inserted_, ++counts_.duplicated;
    }
    return out;
}

}  // namespace livgm::sync
