// SPDX-License-Identifier: MIT
#include "livgm/core/messages.hpp"

namespace livgm::core {

const Header& Message::header() const {
    return std::visit([](const auto& p) -> const Header& { return p->header; }, payload);
}

namespace {
size_t dataBytes(const PointCloud& p) { return p.points.size() * sizeof(LidarPoint); }
size_t dataBytes(const Image& p) { return p.data.size(); }
size_t dataBytes(const CompressedImage& p) { return p.data.size(); }
size_t dataBytes(const CameraInfo& p) { return p.d.size() * sizeof(double); }
size_t dataBytes(const Imu&) { return 0; }
size_t dataBytes(const LidarStatus& p) { return p.device.size(); }
size_t dataBytes(const ScanInfo&) { return 0; }
size_t dataBytes(const FrameInfo&) { return 0; }
size_t dataBytes(const CameraStatus& p) {
    return p.device.size() + p.triggerMode.size() + p.lastError.size();
}
size_t dataBytes(const ImuStatus& p) { return p.device.size() + p.busState.size() + p.lastError.size(); }
size_t dataBytes(const TriggerEvent& p) { return p.line.size(); }
size_t dataBytes(const SyncStatus& p) {
    size_t bytes = p.ptpPortState.size() + p.lastError.size();
    for (const auto& c : p.clocks) bytes += sizeof(c) + c.name.size();
    return bytes;
}
}  // namespace

uint64_t failedBuffers(const CameraStatus& s) {
    return s.timeouts + s.missingPacketFrames + s.aborted + s.sizeMismatches;
}

size_t payloadBytes(const Message& message) {
    return std::visit([](const auto& p) { return sizeof(*p) + dataBytes(*p); }, message.payload);
}

}  // namespace livgm::core
