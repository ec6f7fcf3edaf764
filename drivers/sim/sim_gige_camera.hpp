// SPDX-License-Identifier: MIT
// SimGigeCamera: the rig's MV-CA013 as a GigE Vision device on 127.0.0.N, built on Aravis's own
// fake camera (arv_gv_fake_camera_new_full serves GVCP and GVSP; arv_fake_camera_set_fill_pattern
// lets us draw each frame). Each frame is the synthetic world rendered for the camera's pose at
// the frame's timestamp (SimCamera's renderer: Bayer as the rig file says, global shutter,
// exposure blur), so the real driver (drivers/camera) runs unchanged over a real protocol.
// The frame timestamps are rig time (the fake stamps frames with CLOCK_REALTIME), which the rig
// file says with aravis.device_clock: rig.
// Not yet: Line0. Aravis's GigE fake sends nothing in Line0 mode; free running and the
// software trigger work.
#pragma once

#include <arv.h>

#include <atomic>
#include <memory>

#include "livgm/core/rig_description.hpp"
#include "livgm/drivers/device.hpp"
#include "sim_camera.hpp"

namespace livgm::drivers::sim {

class SimGigeCamera final : public Device {
  public:
    SimGigeCamera(const core::CameraDescription& description, std::shared_ptr<const World> world);
    ~SimGigeCamera() override;

    const std::string& name() const override { return name_; }
    // Starts serving on the simulator's address: from here the camera answers GVCP.
    core::Status configure(core::Bus& bus) override;
    core::Status start() override;
    core::Status stop() override;
    DeviceState state() const override { return state_.load(); }
    std::map<std::string, uint64_t> counters() const override;

  private:
    static void fill(ArvBuffer* buffer, void* self, guint32 exposureUs, guint32 gain,
                     ArvPixelFormat format);

    const core::CameraDescription description_;
    const std::string name_;
    SimCamera renderer_;
    ArvGvFakeCamera* camera_ = nullptr;
    std::atomic<DeviceState> state_{DeviceState::Unconfigured};
    std::atomic<uint64_t> frames_{0};
    std::atomic<uint64_t> unrenderable_{0};  // a size or format the world is not drawn in
};

}  // namespace livgm::drivers::sim
