// SPDX-License-Identifier: MIT
// The sync state of a log as `livgm log info` reports it: the edges of each sync line, the
// last /sync/status (clock models, generator lateness, PTP), what changed in it (a PTP master
// lost, an error), and how many camera frames carry their trigger edge's time.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "livgm/core/messages.hpp"
#include "livgm/recorder/log_event.hpp"

namespace livgm::recorder {

struct SyncHealth {
    bool present = false;  // the log has /sync/ topics
    std::map<std::string, uint64_t> risingEdges;  // per line
    bool hasStatus = false;
    core::SyncStatus last;
    uint64_t framesMatched = 0;  // FrameInfo messages stamped with their trigger edge
    uint64_t framesUnmatched = 0;
    std::vector<LogEvent> events;
};

class SyncHealthTracker {
  public:
    // The CDR payload of one message of the named schema; other schemas are ignored.
    void add(const std::string& schema, std::span<const uint8_t> cdr, int64_t stampNs);
    const SyncHealth& health() const { return health_; }

  private:
    SyncHealth health_;
};

}  // namespace livgm::recorder
