// SPDX-License-Identifier: MIT
// AravisCamera: a GenICam camera (the rig's MV-CA013 on USB3 Vision, its GigE Vision siblings)
// through Aravis, behind the Device interface. It opens the camera the rig file names, brings
// it to the rig's settings (genicam_settings), streams from a fixed pool of buffers, publishes
// good frames with their camera_info and counts every other buffer by what went wrong, and
// when the camera is lost (control lost, or silent) looks for it again once a second and
// re-applies everything. Status, with the stream's counters and the last frame's raw times,
// goes to <prefix>/status about once a second.
#pragma once

#include <arv.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "genicam_settings.hpp"
#include "jpeg_preview.hpp"
#include "timestamp_latch.hpp"
#include "usb_link.hpp"
#include "livgm/core/clock_model.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/drivers/device.hpp"

namespace livgm::drivers::camera {

class AravisCamera final : public Device {
  public:
    // `clock`: the model of the camera's own clock; `matcher`: the sync service's match of
    // frames to trigger edges, for a camera on Line0 (null: stamps from the clock model).
    AravisCamera(const core::CameraDescription& description, std::shared_ptr<core::ClockModel> clock,
                 std::shared_ptr<core::ExposureMatcher> matcher);
    ~AravisCamera() override;

    const std::string& name() const override { return description_.name; }
    core::Status configure(core::Bus& bus) override;
    core::Status start() override;
    core::Status stop() override;
    DeviceState state() const override { return state_.load(); }
    std::map<std::string, uint64_t> counters() const override;
    std::string lastError() const override;

    core::CameraStatus status() const;
    bool isStreaming() const { return streaming_.load(); }

  private:
    using Clock = std::chrono::steady_clock;

    // Opens, configures and starts streaming; on failure says why (and leaves nothing open).
    core::Status open();
    // `answers`: the camera can still be told to stop acquiring (false once it is lost).
    void close(bool answers = true);
    void run();
    void handle(ArvBuffer* buffer);
    void publish(ArvBuffer* buffer, const void* data, size_t size);
    void lose(const std::string& why);
    void publishStatus(bool force);
    void readStreamStatistics();
    static void onControlLost(ArvDevice* device, gpointer self);
    // USB3 Vision: warns when the link cannot carry the stream (usb_link.hpp).
    void checkUsbLink(ArvCamera* camera, const AppliedSettings& applied);
    void resetIfStuckOnUsb();
    // A camera on its own clock (device_clock: free) with a timestamp latch: latches it now and
    // then, and feeds the pair to the clock model (findLatch at each open says which it is).
    void findLatch();
    void latchDeviceClock(Clock::time_point now);

    const core::CameraDescription description_;
    core::Bus* bus_ = nullptr;
    std::atomic<DeviceState> state_{DeviceState::Unconfigured};
    std::atomic<bool> stopRequested_{false};
    std::atomic<bool> streaming_{false};
    std::atomic<bool> controlLost_{false};
    std::thread thread_;

    ArvCamera* camera_ = nullptr;
    ArvStream* stream_ = nullptr;
    AppliedSettings applied_;
    ArvPixelFormat pixelFormat_ = 0;  // as the camera reads it back: frames must carry it
    std::shared_ptr<core::ClockModel> clock_;
    std::shared_ptr<core::ExposureMatcher> matcher_;
    std::optional<JpegPreview> preview_;
    std::optional<TimestampLatch> latch_;  // empty: the clock model is fed by frame arrivals
    Clock::time_point nextLatch_{};
    std::atomic<uint64_t> latchSamples_{0}, latchFailures_{0};
    Clock::time_point lastFrame_{};
    Clock::time_point nextAttempt_{};
    Clock::time_point nextTrigger_{};
    Clock::time_point lastStatus_{};
    bool everConnected_ = false;
    ResetLimiter resetLimiter_;
    // Counters of earlier connections: Aravis's own restart with each stream.
    uint64_t earlierCompleted_ = 0, earlierFailures_ = 0, earlierUnderruns_ = 0;
    uint64_t earlierMissing_ = 0, earlierResent_ = 0, earlierMissingFrames_ = 0;
    uint64_t earlierResendRequests_ = 0;

    mutable std::mutex statusMutex_;
    core::CameraStatus status_;
};

}  // namespace livgm::drivers::camera
