// SPDX-License-Identifier: MIT
#include "scan_assembler.hpp"

namespace livgm::drivers::livox {
namespace {

int64_t floorDiv(int64_t a, int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

}  // namespace

ScanAssembler::ScanAssembler(core::Duration period, std::string frameId, int lines)
    : periodNs_(period.count()), frameId_(std::move(frameId)), lines_(lines) {}

void ScanAssembler::startScan(int64_t window) {
    current_ = std::make_shared<core::PointCloud>();
    current_->header.frameId = frameId_;
    current_->points.reserve(static_cast<size_t>(periodNs_ / kAviaPointIntervalNs) + 256);
    window_ = window;
}

void ScanAssembler::addPacket(core::Stamp packetStamp, std::span<const PacketPoint> points, int64_t spacingNs,
                              uint32_t lostBefore, std::vector<std::shared_ptr<core::PointCloud>>& completed) {
    bool lossCounted = false;
    if (points.empty() && lostBefore > 0 && current_) current_->lostPackets += lostBefore;
    for (const PacketPoint& p : points) {
        const int64_t t = packetStamp.nanoseconds() + p.record * spacingNs;
        const int64_t window = floorDiv(t, periodNs_);
        if (current_ && window != window_) {
            // A point from an earlier window (clock re-estimated backwards) joins the current
            // scan rather than reopening a published one.
            if (window > window_) completed.push_back(std::move(current_)), current_.reset();
        }
        if (!current_) startScan(window);
        if (current_->points.empty()) current_->header.stamp = core::Stamp::fromNanoseconds(t);
        if (!lossCounted) current_->lostPackets += lostBefore, lossCounted = true;
        const int64_t offset = std::max<int64_t>(0, t - current_->header.stamp.nanoseconds());
        current_->points.push_back({p.x, p.y, p.z, static_cast<float>(p.reflectivity), p.tag,
                                    static_cast<uint8_t>(p.record % lines_), static_cast<uint32_t>(offset)});
    }
}

std::shared_ptr<core::PointCloud> ScanAssembler::flush() {
    auto scan = std::move(current_);
    current_.reset();
    if (scan && scan->points.empty()) return nullptr;
    return scan;
}

}  // namespace livgm::drivers::livox
