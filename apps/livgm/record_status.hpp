// SPDX-License-Identifier: MIT
// The live status of a recording: per-topic rate, drops, disk left, elapsed time and current
// file, as one line. On a terminal it is redrawn in place; otherwise it is logged periodically
// (journald keeps it).
#pragma once

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "livgm/core/bus.hpp"
#include "livgm/recorder/recorder.hpp"

namespace livgm::apps {

class RecordStatus {
  public:
    RecordStatus(bool onTerminal, core::Duration logEvery);

    // Takes a sample and returns the line; rates are over the time since the last sample.
    std::string update(const recorder::RecorderCounters& recorder,
                       const std::vector<core::SubscriberCounters>& bus);
    // Redraws (terminal) or logs (when logEvery has passed) the last line.
    void show();
    // Ends the redrawn line so later output starts on a line of its own.
    void finish();

  private:
    bool onTerminal_;
    core::Duration logEvery_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point lastSample_ = start_;
    std::chrono::steady_clock::time_point lastLog_ = start_;
    std::map<std::string, uint64_t> lastCounts_;
    std::string line_;
    bool drawn_ = false;
};

}  // namespace livgm::apps
