// SPDX-License-Identifier: MIT
// DeviceClock: maps an Avia packet's timestamp onto the rig clock, per timestamp type
// (livox-sdk1-protocol.md §8). The sync service replaces the no-sync estimate with a
// proper clock model once it exists; the raw device time always stays in /livox/status.
#pragma once

#include <cstdint>
#include <optional>

#include "data_packet.hpp"
#include "livgm/core/stamp.hpp"

namespace livgm::drivers::livox {

// Thread-bound: the driver's I/O thread.
class DeviceClock {
public:
    // Empty for a time no device sends: a PPS counter past 2 s, or a count beyond 2^62 ns
    // (146 years), which the arithmetic here could not hold.
    std::optional<core::Stamp> toRig(TimestampType type, int64_t deviceNs, core::Stamp received);

    // Forgets the offset estimate: after a reconnect the device may have restarted its clock.
    void reset() { offsetNs_.reset(), ++resets_; }

    uint64_t ppsWraps() const { return ppsWraps_; }
    uint64_t resets() const { return resets_; }

private:
    // No sync: the device counts from power-up. The smallest (receive − device) seen is the
    // offset with the least transport delay in it.
    std::optional<int64_t> offsetNs_;
    int64_t lastDeviceNs_ = 0;
    TimestampType lastType_ = TimestampType::NoSync;
    uint64_t ppsWraps_ = 0;
    uint64_t resets_ = 0;
};

// Counts packets missing from a stream: a gap over 1.8 × the nominal packet period means the
// packets that would have filled it were lost (the vendor ROS driver's rule).
class PacketGapDetector {
public:
    explicit PacketGapDetector(int64_t nominalPeriodNs) : periodNs_(nominalPeriodNs) {}
    void setPeriod(int64_t nominalPeriodNs) { periodNs_ = nominalPeriodNs; }
    // The number of packets lost before this one.
    uint32_t observe(core::Stamp packetStamp);
    void reset() { last_.reset(); }

private:
    int64_t periodNs_;
    std::optional<core::Stamp> last_;
};

}  // namespace livgm::drivers::livox
