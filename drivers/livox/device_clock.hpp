// SPDX-License-Identifier: MIT
// DeviceClock: maps an Avia packet's timestamp onto the rig clock, per timestamp type
// (livox-sdk1-protocol.md §8). A synced device (PTP, GPS, PPS) counts in rig time already; a
// device without sync counts from power-up, and the sync service's model of its clock
// (core::ClockModel, fed with every packet's receive time) maps it. The raw device time always
// stays in /livox/status.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "data_packet.hpp"
#include "livgm/core/clock_model.hpp"
#include "livgm/core/stamp.hpp"

namespace livgm::drivers::livox {

// Thread-bound: the driver's I/O thread.
class DeviceClock {
public:
    // `free`: the model of this device's own clock, for packets without sync.
    explicit DeviceClock(std::shared_ptr<core::ClockModel> free) : free_(std::move(free)) {}

    // Empty for a time no device sends: a PPS counter past 2 s, or a count beyond 2^62 ns
    // (146 years), which the arithmetic here could not hold.
    std::optional<core::Stamp> toRig(TimestampType type, int64_t deviceNs, core::Stamp received);

    // Forgets the offset estimate: after a reconnect the device may have restarted its clock.
    void reset() { free_->reset(), ++resets_; }

    uint64_t ppsWraps() const { return ppsWraps_; }
    uint64_t resets() const { return resets_; }

private:
    std::shared_ptr<core::ClockModel> free_;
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
