// SPDX-License-Identifier: MIT
#include "sim_l515.hpp"

#include "livgm/drivers/camera_info.hpp"

#include <algorithm>
#include <cstring>

namespace livgm::drivers::sim {

SimL515::SimL515(const core::CameraDescription& description, std::shared_ptr<const World> world,
                 std::shared_ptr<l515::FakeVideoNode> node)
    : PeriodicDevice(description.name + "-sim", periodOf(description.rateHz), world->clockOrigin()),
      description_(description),
      kind_(l515::streamKindOf(description.encoding).value_or(l515::StreamKind::Depth)),
      renderer_(description, std::move(world)),
      node_(std::move(node)) {}

std::vector<uint8_t> SimL515::frameBytes(core::Stamp stamp) const {
    const auto image = renderer_.render(stamp);
    const size_t pixels = size_t{image->width} * image->height;
    std::vector<uint8_t> bytes;
    switch (kind_) {
        case l515::StreamKind::Depth: {
            // Millimetres to the camera's 0.25 mm counts; beyond 16.38 m the count saturates.
            bytes.resize(pixels * 2);
            for (size_t i = 0; i < pixels; ++i) {
                uint16_t mm;
                std::memcpy(&mm, &image->data[i * 2], 2);
                const auto raw = static_cast<uint16_t>(std::min<uint32_t>(uint32_t{mm} * 4, 65535));
                std::memcpy(&bytes[i * 2], &raw, 2);
            }
            break;
        }
        case l515::StreamKind::Color:
            bytes.resize(pixels * 2);
            l515::rgbToYuyv(image->data.data(), bytes.data(), image->width, image->height);
            break;
        case l515::StreamKind::Infrared: bytes = image->data; break;
    }
    return bytes;
}

void SimL515::produce(core::Stamp stamp) {
    if (!node_->streaming()) return;  // nobody streams: the camera sends nothing
    // A real camera never falls behind; a renderer on a busy machine can. A frame more than a
    // period late is skipped (not sent, so no sequence number is used up) rather than delivered
    // ever later.
    if (core::rigNow() - stamp > period()) {
        ++behind_;
        return;
    }
    const std::vector<uint8_t> bytes = frameBytes(stamp);
    // uvcvideo stamps the start of the frame on CLOCK_MONOTONIC; the rendered stamp is the
    // frame's middle (a rolling shutter's middle row).
    const int64_t monotonic = core::clockNowNs(CLOCK_MONOTONIC);
    const int64_t realMinusMono = core::clockNowNs(CLOCK_REALTIME) - monotonic;
    const int64_t startNs = (stamp - halfReadout(description_)).nanoseconds() - realMinusMono;
    const auto delivered = node_->deliver(bytes.data(), bytes.size(), startNs);
    if (delivered == l515::FakeVideoNode::Delivery::Delivered) ++frames_;
    if (delivered == l515::FakeVideoNode::Delivery::Lost) ++lost_;
}

std::map<std::string, uint64_t> SimL515::counters() const {
    return {{"frames_sent", frames_.load()}, {"frames_lost_no_buffer", lost_.load()}, {"frames_behind", behind_.load()}};
}

}  // namespace livgm::drivers::sim
