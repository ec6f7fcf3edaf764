// SPDX-License-Identifier: MIT
// FrameClock: maps a camera's own frame timestamps onto rig time until the sync service pairs
// frames with trigger edges (issue 11). Each frame gives one pair (device time, host time of
// its first packet); the host time is late by the transport and whatever the camera spent
// between exposure and sending, never early, so the smallest (host - device) of a recent window
// is the offset with the least delay in it. The window lets the estimate follow the two clocks'
// drift (tens of ppm: a few us per second) and forget a reset.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

namespace livgm::drivers::camera {

class FrameClock {
  public:
    explicit FrameClock(size_t window = 64) : window_(window) {}

    // The rig time of a frame the camera stamped `deviceNs`, received at `receivedNs` (rig
    // time). A camera without a clock (device time 0) gets its receive time.
    int64_t toRig(int64_t deviceNs, int64_t receivedNs);
    // A latched pair (the camera's timestamp latch read with the host time around it) is an
    // offset with almost no delay in it: it replaces the window's floor until the next reset.
    void latch(int64_t deviceNs, int64_t hostNs);
    // After a reconnect the camera may have restarted its clock.
    void reset();

    std::optional<int64_t> offsetNs() const;

  private:
    size_t window_;
    std::deque<int64_t> offsets_;  // host - device, the most recent frames
    std::optional<int64_t> latched_;
};

}  // namespace livgm::drivers::camera
