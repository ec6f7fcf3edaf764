// SPDX-License-Identifier: MIT
// EdgeFaults: what a bad trigger line does to the records of its edges, put in on purpose on the
// simulated rig (`sync.fake_faults`, fake chip only) so that a recording shows the frame↔edge
// matching holds through them: a record lost, a record duplicated 30 µs later (a bouncing line),
// and a spurious edge between two real ones (noise). Seeded: a run draws the same faults.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "livgm/core/messages.hpp"
#include "livgm/core/sync_description.hpp"

namespace livgm::sync {

struct EdgeFaultCounts {
    uint64_t lost = 0, duplicated = 0, spurious = 0;
};

// Not thread-safe: one line's edges come from one thread.
class EdgeFaults {
  public:
    EdgeFaults(const core::SyncDescription::FakeFaults& rates, int64_t periodNs);

    // The records to publish for one rising edge, in time order. Sequences run on from the
    // records already given out, so an inserted record takes a number and a lost one leaves
    // a gap. A spurious edge comes before the real one, 20-80 % of a period earlier, with its
    // own time as raw time (no edge was planned there); a duplicate keeps the planned time.
    std::vector<core::TriggerEvent> apply(const core::TriggerEvent& edge);

    EdgeFaultCounts counts() const { return counts_; }

  private:
    core::SyncDescription::FakeFaults rates_;
    int64_t periodNs_;
    std::mt19937_64 random_;
    uint32_t inserted_ = 0;
    EdgeFaultCounts counts_;
};

}  // namespace livgm::sync
