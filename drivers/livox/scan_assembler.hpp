// SPDX-License-Identifier: MIT
// ScanAssembler: cuts the Avia's continuous point stream into scans of a fixed period on the
// rig clock ([k·P, (k+1)·P)), each stamped with its first point and carrying per-point offsets.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "data_packet.hpp"
#include "livgm/core/messages.hpp"
#include "livgm/core/recycling_pool.hpp"

namespace livgm::drivers::livox {

// Thread-bound.
class ScanAssembler {
public:
    ScanAssembler(core::Duration period, std::string frameId, int lines);

    // Adds one packet's points; `packetStamp` is the rig time of its first record, records
    // are `recordSpacingNs` apart; `lostBefore` counts packets missing just before it.
    // Completed scans are appended to `completed`.
    void addPacket(core::Stamp packetStamp, std::span<const PacketPoint> points, int64_t recordSpacingNs,
                   uint32_t lostBefore, std::vector<std::shared_ptr<core::PointCloud>>& completed);

    // The scan in progress, if it has points (at shutdown or when the device is lost).
    std::shared_ptr<core::PointCloud> flush();

private:
    void startScan(int64_t window);

    const int64_t periodNs_;
    const std::string frameId_;
    const int lines_;
    core::RecyclingPool<core::PointCloud> pool_;
    std::shared_ptr<core::PointCloud> current_;
    int64_t windowEndNs_ = 0;
    size_t lastScanSize_ = 0;  // (k + 1) · P for the current scan's window k
};

}  // namespace livgm::drivers::livox
