// SPDX-License-Identifier: MIT
// FakeVideoNode: a V4L2 capture node that behaves as uvcvideo does for the L515's formats, for
// machines without the camera or a V4L2 loopback module. The driver opens it through the same
// VideoDevice interface as a real /dev/videoN; a simulated camera, or a test, delivers frames
// on the camera side. What it reproduces, after uvcvideo and videobuf2 (uvc_v4l2.c, uvc_queue.c,
// uvc_video.c, videobuf2-core.c):
//   - format negotiation: an unknown pixel format becomes the node's default one, a size the
//     camera lacks becomes the nearest one it has (uvc_v4l2_try_format's rule), and a format
//     change resets the frame interval;
//   - the first handle that sets a format or asks for buffers owns the stream: another gets
//     EBUSY; S_FMT and S_PARM with buffers allocated or streaming get EBUSY;
//   - buffer states: QBUF of a buffer already queued, a bad index or memory type, DQBUF before
//     STREAMON, STREAMON without buffers: EINVAL; DQBUF with nothing done: EAGAIN;
//   - the frame sequence counts every frame the camera sends, also those lost for want of a
//     queued buffer, so a gap always means lost frames (uvc_video_decode_start);
//   - a frame of the wrong length is flagged V4L2_BUF_FLAG_ERROR (uvc_video_validate_buffer),
//     and delivered as such (the module's nodrop=1) or dropped and requeued (nodrop=0);
//   - timestamps on CLOCK_MONOTONIC at the start of the frame (TIMESTAMP_MONOTONIC | TSTAMP_SRC_SOE);
//   - unplug: every ioctl and mmap of an open handle gets ENODEV, poll POLLERR | POLLHUP, the
//     node is gone (open: ENOENT) until it is plugged back in, as a fresh device.
// Not reproduced: USERPTR and DMABUF memory (EINVAL here), read(), controls, the metadata node.
#pragma once

#include <linux/videodev2.h>

#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "video_device.hpp"

namespace livgm::drivers::l515 {

struct FakeVideoFormat {
    uint32_t fourcc = 0;
    std::string description;
    std::vector<std::pair<uint32_t, uint32_t>> sizes;  // discrete sizes, the first the default
    uint32_t framesPerSecond = 30;
};

struct FakeVideoNodeSpec {
    std::string path = "/dev/video0";
    std::string card = "Intel(R) RealSense(TM) 515";
    std::string busInfo = "usb-0000:00:14.0-1";
    std::vector<FakeVideoFormat> formats;  // the first is the default
    bool deliverErrorFrames = true;  // uvcvideo's nodrop parameter: flagged buffers reach user space
};

// The L515's depth node (interface 0: Z16 and GREY at 1024x768, 640x480, 320x240) and colour
// node (interface 4: YUYV at 1920x1080, 1280x720, 960x540), all at 30 frames per second.
FakeVideoNodeSpec l515DepthNodeSpec(std::string path);
FakeVideoNodeSpec l515ColorNodeSpec(std::string path);

class FakeVideoNode : public std::enable_shared_from_this<FakeVideoNode> {
  public:
    static std::shared_ptr<FakeVideoNode> create(FakeVideoNodeSpec spec);

    // A new handle on the node, as open(2) gives one; NotFound while unplugged.
    core::Result<std::unique_ptr<VideoDevice>> open();

    // The camera side. The frame goes into the oldest queued buffer with the next sequence
    // number and the given CLOCK_MONOTONIC start-of-frame time. `size` other than the format's
    // sizeimage is a broken frame (flagged, or dropped when deliverErrorFrames is off), as is
    // `corrupt`. Without a queued buffer the frame is lost, but its sequence number is used up.
    enum class Delivery { Delivered, Lost, NotStreaming, Unplugged };
    Delivery deliver(const uint8_t* bytes, size_t size, int64_t monotonicNs, bool corrupt = false);
    void unplug();
    void replug();

    // The negotiated format (what a frame must match) and whether a handle streams.
    v4l2_pix_format format() const;
    bool streaming() const;
    uint64_t framesLost() const;

    // For the handles (FakeVideoHandle); not part of the camera-side interface.
    int ioctl(uint64_t handle, uint64_t generation, unsigned long request, void* argument);
    void* mmap(uint64_t generation, size_t length, int64_t offset, int& error);
    void munmap(void* address);
    short poll(uint64_t handle, uint64_t generation, int timeoutMs);
    void close(uint64_t handle, uint64_t generation);

  private:
    explicit FakeVideoNode(FakeVideoNodeSpec spec);
    enum class BufferState { Dequeued, Queued, Done };
    struct Buffer {
        std::shared_ptr<std::vector<uint8_t>> memory;
        BufferState state = BufferState::Dequeued;
        v4l2_buffer info{};
    };
    void resetLocked();
    v4l2_pix_format tryFormatLocked(const v4l2_pix_format& asked) const;
    bool ownsOrClaims(uint64_t handle);
    int requestBuffers(uint64_t handle, v4l2_requestbuffers& request);
    void freeBuffersLocked();
    int queue(uint64_t handle, v4l2_buffer& buffer);
    int dequeue(uint64_t handle, v4l2_buffer& buffer);
    void streamOffLocked();

    const FakeVideoNodeSpec spec_;
    mutable std::mutex mutex_;
    std::condition_variable done_;
    bool plugged_ = true;
    uint64_t generation_ = 1;  // a replug is a new device: old handles stay dead
    uint64_t nextHandle_ = 1;
    uint64_t owner_ = 0;       // the handle that owns the stream; 0 none
    v4l2_pix_format format_{};
    uint32_t intervalDenominator_ = 30;
    std::vector<Buffer> buffers_;
    // What is mapped, by address: a buffer freed (or a device unplugged) while mapped keeps its
    // memory until it is unmapped, as the kernel keeps the pages of a live mapping.
    std::map<void*, std::shared_ptr<std::vector<uint8_t>>> mappings_;
    std::deque<uint32_t> queued_, doneList_;
    bool streaming_ = false;
    uint32_t sequence_ = 0;
    bool firstFrame_ = true;
    uint64_t lost_ = 0;
};

}  // namespace livgm::drivers::l515
