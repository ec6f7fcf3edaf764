// SPDX-License-Identifier: MIT
#include "scan_assembler.hpp"

#include <algorithm>

namespace livgm::drivers::livox {
namespace {

int64_t floorDiv(int64_t a, int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

}  // namespace

ScanAssembler::ScanAssembler(core::Duration period, std::string frameId, int lines)
    : periodNs_(period.count()),
      frameId_(std::move(frameId)),
      lines_(lines),
      // A few scans are in flight at once (recorder, live mapping); keep that many buffers.
      pool_(8, [](core::PointCloud& cloud) {
          cloud.points.clear();
          cloud.lostPackets = 0;
          cloud.packets = 0;
          cloud.header = {};
      }) {}

void ScanAssembler::startScan(int64_t window) {
    current_ = pool_.acquire();
    current_->header.frameId = frameId_;
    // A scan holds about as many points as the last one (dual and triple return: 2x and 3x).
    current_->points.reserve(
        std::max(lastScanSize_, static_cast<size_t>(periodNs_ / kAviaPointIntervalNs)) + 256);
    windowEndNs_ = (window + 1) * periodNs_;
}

void ScanAssembler::addPacket(core::Stamp packetStamp, std::span<const PacketPoint> points,
                              int64_t spacingNs, uint32_t lostBefore,
                              std::vector<std::shared_ptr<core::PointCloud>>& completed) {
    if (points.empty()) {
        if (lostBefore > 0 && current_) current_->lostPackets += lostBefore;
        return;
    }
    const int64_t base = packetStamp.nanoseconds();
    // A hole belongs to the scan whose window held the missing packets: when it straddles the
    // end of the current window, the packets that started before that end are the current scan's.
    uint32_t lostForNextScan = 0;
    if (lostBefore > 0 && current_ && base >= windowEndNs_) {
        const int64_t packetSpanNs = (static_cast<int64_t>(points.back().record) + 1) * spacingNs;
        const int64_t afterEnd =
            packetSpanNs > 0 ? (base - windowEndNs_) / packetSpanNs : lostBefore;
        lostForNextScan = static_cast<uint32_t>(std::min<int64_t>(lostBefore, afterEnd));
        current_->lostPackets += lostBefore - lostForNextScan;
    } else {
        lostForNextScan = lostBefore;
    }
    bool lossCounted = false;
    for (const PacketPoint& p : points) {
        const int64_t t = base + p.record * spacingNs;
        // Compare against the window's end; divide only when a new scan starts. A point from an
        // earlier window (the clock re-estimated backwards) joins the current scan rather than
        // reopening one already published.
        if (current_ && t >= windowEndNs_) {
            lastScanSize_ = current_->points.size();
            completed.push_back(std::move(current_));
            current_.reset();
        }
        if (!current_) {
            startScan(floorDiv(t, periodNs_));
            current_->header.stamp = core::Stamp::fromNanoseconds(t);
        }
        if (!lossCounted)
            current_->lostPackets += lostForNextScan, ++current_->packets, lossCounted = true;
        const int64_t offset = std::max<int64_t>(0, t - current_->header.stamp.nanoseconds());
        current_->points.push_back({p.x, p.y, p.z, static_cast<float>(p.reflectivity), p.tag,
                                    static_cast<uint8_t>(p.record % lines_),
                                    static_cast<uint32_t>(offset)});
    }
}

std::shared_ptr<core::PointCloud> ScanAssembler::flush() {
    auto scan = std::move(current_);
    current_.reset();
    if (scan && scan->points.empty()) return nullptr;
    return scan;
}

}  // namespace livgm::drivers::livox
