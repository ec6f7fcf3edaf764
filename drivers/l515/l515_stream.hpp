// SPDX-License-Identifier: MIT
// L515Stream: one stream of a RealSense L515 (depth, colour or infrared) through uvcvideo and
// V4L2, without librealsense. Sets the rig file's mode (VIDIOC_S_FMT, VIDIOC_S_PARM) and reads
// back what the kernel chose; streams from a small mmap ring (poll, DQBUF, QBUF); stamps each
// frame from its CLOCK_MONOTONIC buffer time through the clock model "v4l2/<name>"; counts
// sequence gaps as lost frames and drops (and counts) error-flagged and short buffers. Depth is
// published as 16UC1 millimetres (the camera's unit is 0.25 mm), colour as rgb8, infrared as
// mono8, each with its camera_info, on <topic_prefix>/image_raw and /camera_info; health on
// <topic_prefix>/status (livgm_msgs/CameraStatus). A node that vanishes (unplugged, a USB
// reset) or stalls is lost and reopened every second.
#pragma once

#include <atomic>
#include <mutex>
#include <thread>

#include "buffer_verdict.hpp"
#include "l515_formats.hpp"
#include "livgm/core/clock_model.hpp"
#include "livgm/core/recycling_pool.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/drivers/status_thread_device.hpp"
#include "video_device.hpp"

namespace livgm::drivers::l515 {

// Finds and opens the stream's node: discovery on the rig, the fake node for the simulated twin.
using StreamNodeOpener = std::function<core::Result<std::unique_ptr<VideoDevice>>()>;

class L515Stream final : public StatusThreadDevice<core::CameraStatus> {
  public:
    L515Stream(const core::CameraDescription& description, StreamNodeOpener open,
               std::shared_ptr<core::ClockModel> clock);
    ~L515Stream() override;

    const std::string& name() const override { return description_.name; }
    // Opens the node and sets the mode: a missing camera, a node without the stream's format
    // or a size the kernel changed fails here, with what to check. Later losses reopen.
    core::Status configure(core::Bus& bus) override;
    std::map<std::string, uint64_t> counters() const override;
    std::string lastError() const override;

  private:
    struct MappedBuffer {
        void* address = nullptr;
        size_t length = 0;
    };
    core::Status openStream();
    core::Status setMode();
    core::Status mapBuffers();
    core::Status startStreaming();
    void closeStream();
    void run() override;
    void beforeRun() override;
    // Dequeues what is done; false when the node failed (it is then lost).
    bool drain();
    void onBuffer(const v4l2_buffer& buffer);
    void publishFrame(const v4l2_buffer& buffer, const BufferVerdict& verdict);
    void observeClocks();
    void lose(const std::string& why);

    const core::CameraDescription description_;
    const StreamKind kind_;
    StreamNodeOpener open_;
    std::shared_ptr<core::ClockModel> clock_;

    std::unique_ptr<VideoDevice> node_;
    v4l2_pix_format format_{};
    std::vector<MappedBuffer> buffers_;
    bool streaming_ = false;
    SequenceTracker sequence_;
    core::RecyclingPool<core::Image> images_;
    bool warnedUnstamped_ = false;
    std::atomic<uint64_t> threadCpuNs_{0};  // the I/O thread's CPU time, for the counters
    std::chrono::steady_clock::time_point lastFrame_{}, nextOpen_{}, lastClockPair_{};
};

}  // namespace livgm::drivers::l515
