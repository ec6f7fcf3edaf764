// SPDX-License-Identifier: MIT
// PulseTrain: where the edges of a generated line fall. The rising edges are phase-locked to
// whole seconds of rig time: a train of N Hz rises at .000 and every 1/N s after, so a 10 Hz
// camera trigger lines up with the LiDAR's 100 ms scans and with the PPS. Rates are whole
// numbers of pulses per second (1 for the PPS; 10, 20, 30 for the camera).
#pragma once

#include <cstdint>
#include <string>

#include "livgm/core/status.hpp"

namespace livgm::sync {

struct PulseTrainSpec {
    std::string line;          // the rig file's name for it
    unsigned offset = 0;       // GPIO line offset on the chip
    unsigned rateHz = 10;
    int64_t widthNs = 1'000'000;
};

// Refuses what cannot be generated: a rate outside 1..1000 Hz, a width of zero or one that
// leaves no low time.
core::Status validate(const PulseTrainSpec& spec);

class PulseTrain {
  public:
    explicit PulseTrain(PulseTrainSpec spec) : spec_(std::move(spec)) {}

    const PulseTrainSpec& spec() const { return spec_; }
    // The n-th rising edge since the Unix epoch, in rig nanoseconds.
    int64_t risingEdge(int64_t n) const;
    // The index of the first rising edge at or after `rigNs`.
    int64_t firstEdgeAtOrAfter(int64_t rigNs) const;

  private:
    PulseTrainSpec spec_;
};

}  // namespace livgm::sync
