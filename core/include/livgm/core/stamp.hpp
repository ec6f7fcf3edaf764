// SPDX-License-Identifier: MIT
// Stamp: a point on the rig clock, in integer nanoseconds (DESIGN.md §4).
#pragma once

#include <chrono>
#include <compare>
#include <cstdint>
#include <ctime>

namespace livgm::core {

using Duration = std::chrono::nanoseconds;

// Rig time is the host's CLOCK_REALTIME as disciplined by PTP/chrony. A Stamp is kept as a
// signed count so that differences and pre-epoch device times never wrap silently.
class Stamp {
  public:
    constexpr Stamp() = default;
    static constexpr Stamp fromNanoseconds(int64_t ns) { return Stamp(ns); }
    static constexpr Stamp fromSeconds(double s) { return Stamp(static_cast<int64_t>(s * 1e9)); }

    constexpr int64_t nanoseconds() const { return ns_; }
    constexpr double seconds() const { return static_cast<double>(ns_) * 1e-9; }
    // The ROS 2 builtin_interfaces/Time split: whole seconds and a non-negative remainder.
    constexpr int32_t rosSeconds() const { return static_cast<int32_t>(floorDiv(ns_, kPerSecond)); }
    constexpr uint32_t rosNanoseconds() const {
        return static_cast<uint32_t>(ns_ - floorDiv(ns_, kPerSecond) * kPerSecond);
    }

    constexpr Stamp operator+(Duration d) const { return Stamp(ns_ + d.count()); }
    constexpr Stamp operator-(Duration d) const { return Stamp(ns_ - d.count()); }
    constexpr Duration operator-(Stamp other) const { return Duration(ns_ - other.ns_); }
    constexpr Stamp& operator+=(Duration d) {
        ns_ += d.count();
        return *this;
    }
    constexpr auto operator<=>(const Stamp&) const = default;

  private:
    static constexpr int64_t kPerSecond = 1'000'000'000;
    constexpr explicit Stamp(int64_t ns) : ns_(ns) {}
    static constexpr int64_t floorDiv(int64_t a, int64_t b) {
        return a / b - ((a % b != 0) && ((a < 0) != (b < 0)));
    }
    int64_t ns_ = 0;
};

// The rig clock now (CLOCK_REALTIME). Receive times of every message come from here.
Stamp rigNow();
// One read of any clock in nanoseconds: CLOCK_MONOTONIC for the kernel's event and buffer
// times (GPIO, V4L2), CLOCK_THREAD_CPUTIME_ID for a thread's CPU time.
int64_t clockNowNs(clockid_t clock);

constexpr double toSeconds(Duration d) { return static_cast<double>(d.count()) * 1e-9; }

}  // namespace livgm::core
