// SPDX-License-Identifier: MIT
// MinDelayClock: the sync module's ClockModel. Every pair's host time is late by a transport
// delay that varies and is never negative, so within each window of device time (1 s by default)
// the pair with the least delay is the best witness of the offset. A straight line through the
// windows' best pairs gives the drift between the two clocks (once five windows span 4 s), and
// it is lowered until it passes under every one of them (the lower envelope: every pair was late,
// none early) to give the offset. A window that
// closes far off the line the windows before it predict (a burst of delay that lasted the whole
// window) is left out of the fit; three such windows in a row are a step of the device clock,
// and the line starts over from them.
#pragma once

#include <deque>
#include <mutex>

#include "livgm/core/clock_model.hpp"

namespace livgm::sync {

struct MinDelayClockOptions {
    int64_t windowNs = 1'000'000'000;  // device time per window
    size_t windows = 60;               // how many windows the line is fitted through
    // A window is an outlier when it closes further than this, or 5 times the line's residual,
    // from where the line put it.
    int64_t outlierFloorNs = 500'000;
};

class MinDelayClock : public core::ClockModel {
  public:
    explicit MinDelayClock(MinDelayClockOptions options = {}) : options_(options) {}

    void observe(int64_t deviceNs, core::Stamp host) override;
    std::optional<core::Stamp> toRig(int64_t deviceNs) const override;
    void reset() override;
    core::ClockEstimate estimate() const override;

  private:
    struct Window {
        int64_t index = 0;     // device time / windowNs
        int64_t deviceNs = 0;  // of the least-delayed pair
        int64_t offsetNs = 0;  // its host − device
        bool rejected = false;
    };
    void refit();
    void closeWindow(Window& window);
    void clearLocked();

    const MinDelayClockOptions options_;
    mutable std::mutex mutex_;
    std::deque<Window> windows_;
    core::ClockEstimate fit_;
    int64_t lastDeviceNs_ = 0;
    double residualNs_ = 0;  // rms of the fit's windows about its line
    int farRun_ = 0;         // windows in a row that closed off the line
    uint64_t pairs_ = 0;
    uint64_t resets_ = 0;
};

}  // namespace livgm::sync
