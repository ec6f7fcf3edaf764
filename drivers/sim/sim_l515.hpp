// SPDX-License-Identifier: MIT
// SimL515: the simulated twin of one L515 stream. Renders the world as SimCamera does (depth in
// millimetres, colour with its rolling shutter) and serves each frame as the camera does over
// uvcvideo, in the camera's own units (Z16 in 0.25 mm, YUYV, GREY) with a CLOCK_MONOTONIC
// start-of-frame time, through a FakeVideoNode, so that the rig's l515 driver reads it through
// its own V4L2 code.
#pragma once

#include <atomic>

#include "../l515/fake_video_node.hpp"
#include "../l515/l515_formats.hpp"
#include "livgm/drivers/periodic_device.hpp"
#include "sim_camera.hpp"

namespace livgm::drivers::sim {

class SimL515 final : public PeriodicDevice {
  public:
    SimL515(const core::CameraDescription& description, std::shared_ptr<const World> world,
            std::shared_ptr<l515::FakeVideoNode> node);
    std::map<std::string, uint64_t> counters() const override;

    // The frame of `stamp` in the node's format, as the camera would send it.
    std::vector<uint8_t> frameBytes(core::Stamp stamp) const;

  private:
    void produce(core::Stamp stamp) override;

    const core::CameraDescription description_;
    const l515::StreamKind kind_;
    SimCamera renderer_;
    std::shared_ptr<l515::FakeVideoNode> node_;
    std::atomic<uint64_t> frames_{0}, lost_{0}, behind_{0};
};

}  // namespace livgm::drivers::sim
