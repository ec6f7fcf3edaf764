// SPDX-License-Identifier: MIT
// SimGigeCamera: the rig's MV-CA013 as a GigE Vision device on 127.0.0.N, built on Aravis's own
// fake camera (arv_gv_fake_camera_new_full serves GVCP and GVSP; arv_fake_camera_set_fill_pattern
// lets us draw each frame). Each frame is the synthetic world rendered for the camera's pose at
// the frame's timestamp (SimCamera's renderer: Bayer as the rig file says, global shutter,
// exposure blur), so the real driver (drivers/camera) runs unchanged over a real protocol.
// The frame timestamps are rig time (the fake stamps frames with CLOCK_REALTIME), which the rig
// file says with aravis.device_clock: rig, unless simulator.clock gives the camera a clock of its
// own; its timestamp latch reads the same clock.
// Line0, the rig's hardware trigger: Aravis's GigE fake sends nothing in Line0 mode, so for a
// rig file that triggers on Line0 the simulator serves a GenICam file with the TriggerSource
// entries renumbered (sim_camera_genicam.hpp) and fires the fake's software trigger itself on a
// simulated trigger line: rising edges at the rig's rate, phase-locked to rig time (at 10 Hz at
// .000, .100, ... of each second), or the sync service's fake GPIO line where there is one.
// The driver sees the features it sees on the real camera.
#pragma once

#include <arv.h>

#include <atomic>
#include <condition_variable>
#include <cmath>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "livgm/core/clock_model.hpp"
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

    // A fault for tests: one of the fake's registers changed behind the driver's back, as a
    // second controller or the camera's firmware might (a width, a pixel format). After
    // configure().
    void changeRegisterBehindTheDriver(uint32_t address, uint32_t value);

    // Rising edges of the simulated trigger line so far.
    uint64_t triggerEdges() const { return edges_.load(); }
    // Line0 from the rig's trigger line (the sync service's fake chip) in place of the camera's
    // own timer on the rig clock's grid; false, and the timer, where there is none. Before
    // start().
    bool connectTriggerInput(core::ClockProvider& lines);

  private:
    void runTriggerLine();
    void runLatch();  // serves the timestamp latch (sim_camera_genicam.hpp)
    // The camera's own clock at a rig time: rig time itself unless simulator.clock gives it one.
    int64_t deviceTimeNs(core::Stamp rig) const;
    int64_t triggerPeriodNs() const { return std::llround(1e9 / description_.rateHz); }
    // When to set the fake's software trigger next; empty when stopping.
    std::optional<int64_t> nextTriggerAt();
    // What the rig's trigger line asks of the camera: the times to set the fake's trigger. The
    // line's thread holds it only weakly, so a camera gone first is no harm to it.
    struct LineInput {
        std::mutex mutex;
        std::condition_variable rose;
        std::deque<int64_t> pending;
    };
    static void fill(ArvBuffer* buffer, void* self, guint32 exposureUs, guint32 gain,
                     ArvPixelFormat format);

    const core::CameraDescription description_;
    const std::string name_;
    SimCamera renderer_;
    ArvGvFakeCamera* camera_ = nullptr;
    std::atomic<DeviceState> state_{DeviceState::Unconfigured};
    std::atomic<uint64_t> frames_{0};
    std::atomic<uint64_t> unrenderable_{0};  // a size or format the world is not drawn in
    std::string genicamFile_;  // the GenICam file it serves (sim_camera_genicam.hpp)
    std::thread triggerLine_;
    std::atomic<bool> stopTriggers_{false};
    std::atomic<uint64_t> edges_{0};
    std::atomic<uint64_t> missed_{0};  // edges let pass without exposing (simulator.missed_triggers)
    // With simulator.clock: when its own clock started (rig time); frames carry that clock's time.
    const core::Stamp powerOn_ = core::rigNow() - std::chrono::seconds(4321);
    std::shared_ptr<LineInput> line_;  // set when driven by the rig's trigger line
    std::thread latchLoop_;
    std::atomic<bool> stopLatch_{false};
    std::atomic<uint64_t> latches_{0};
};

}  // namespace livgm::drivers::sim
