// SPDX-License-Identifier: MIT
// VideoDevice: one open V4L2 node, as narrow as the driver needs it (open, ioctl, mmap, poll,
// close). The real one makes the system calls on /dev/videoN (linux_video_device.hpp); the
// fake behaves as uvcvideo does for the L515's formats (fake_video_node.hpp), so the tests run
// the real driver code on machines without a camera or a V4L2 loopback module.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "livgm/core/status.hpp"

namespace livgm::drivers::l515 {

class VideoDevice {
  public:
    virtual ~VideoDevice() = default;  // closes the node (and unmaps nothing: munmap first)
    // The node as messages name it ("/dev/video2").
    virtual const std::string& path() const = 0;
    // 0, or the errno the kernel would give (EINVAL, EBUSY, EAGAIN, ENODEV, ...). EINTR is retried.
    virtual int ioctl(unsigned long request, void* argument) = 0;
    // Maps a buffer that VIDIOC_QUERYBUF described; nullptr with `error` set when refused.
    virtual void* mmap(size_t length, int64_t offset, int& error) = 0;
    virtual void munmap(void* address, size_t length) = 0;
    // poll() on the node for up to `timeoutMs`: the revents (POLLIN, POLLERR, POLLHUP), 0 on
    // timeout.
    virtual short poll(short events, int timeoutMs) = 0;
};

// Opens a node non-blocking (DQBUF then says EAGAIN rather than waiting).
using VideoDeviceOpener = std::function<core::Result<std::unique_ptr<VideoDevice>>(const std::string& path)>;

// What an errno from a V4L2 call means, for messages: "EBUSY (Device or resource busy)".
std::string errnoText(int error);

}  // namespace livgm::drivers::l515
