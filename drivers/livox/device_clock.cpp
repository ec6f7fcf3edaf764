// SPDX-License-Identifier: MIT
#include "device_clock.hpp"

#include <cmath>

namespace livgm::drivers::livox {

namespace {
constexpr int64_t kSecond = 1'000'000'000;
}

std::optional<core::Stamp> DeviceClock::toRig(TimestampType type, int64_t deviceNs, core::Stamp received) {
    constexpr int64_t kLargest = int64_t{1} << 62;
    if (deviceNs < 0 || deviceNs > kLargest || (type == TimestampType::Pps && deviceNs >= 2 * kSecond)) {
        return std::nullopt;
    }
    // Another time base: the pairs of the old one say nothing about the new one.
    if (type != lastType_ && lastType_ == TimestampType::NoSync) free_->reset();
    switch (type) {
        case TimestampType::Ptp:  // the PTP master's time scale is the rig clock
        case TimestampType::Gps:  // UTC, already decoded
            lastType_ = type, lastDeviceNs_ = deviceNs;
            return core::Stamp::fromNanoseconds(deviceNs);
        case TimestampType::Pps: {
            // The counter restarts at every PPS edge, and the edges sit on whole rig seconds:
            // the edge this packet counts from is the whole second nearest to receive − counter.
            if (lastType_ == type && deviceNs < lastDeviceNs_) ++ppsWraps_;
            lastType_ = type, lastDeviceNs_ = deviceNs;
            const int64_t edge = received.nanoseconds() - deviceNs;
            const int64_t second = (edge + kSecond / 2) / kSecond * kSecond;
            return core::Stamp::fromNanoseconds(second + deviceNs);
        }
        default: break;
    }
    // No sync. A device clock that went backwards means the device restarted: start over.
    if (lastType_ == type && deviceNs + kSecond < lastDeviceNs_) free_->reset(), ++resets_;
    lastType_ = type, lastDeviceNs_ = deviceNs;
    free_->observe(deviceNs, received);
    return free_->toRig(deviceNs);
}

uint32_t PacketGapDetector::observe(core::Stamp stamp) {
    // Longer than this, a gap is a jump of the device's clock (a re-sync), not lost packets.
    constexpr int64_t kDiscontinuityNs = 10'000'000'000;
    uint32_t lost = 0;
    if (last_ && stamp > *last_) {
        const int64_t gap = (stamp - *last_).count();
        if (gap < kDiscontinuityNs && gap > periodNs_ + periodNs_ * 4 / 5) {
            lost = static_cast<uint32_t>(std::llround(static_cast<double>(gap) / periodNs_) - 1);
        }
    }
    last_ = stamp;
    return lost;
}

}  // namespace livgm::drivers::livox
