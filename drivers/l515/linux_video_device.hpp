// SPDX-License-Identifier: MIT
// LinuxVideoDevice: the real VideoDevice, the system calls on a /dev/videoN node.
#pragma once

#include "video_device.hpp"

namespace livgm::drivers::l515 {

class LinuxVideoDevice final : public VideoDevice {
  public:
    // Opens `path` O_RDWR | O_NONBLOCK | O_CLOEXEC. NotFound when the node is not there (the
    // camera unplugged, or another /dev/videoN than named), IoError when it refuses.
    static core::Result<std::unique_ptr<VideoDevice>> open(const std::string& path);
    ~LinuxVideoDevice() override;

    const std::string& path() const override { return path_; }
    int ioctl(unsigned long request, void* argument) override;
    void* mmap(size_t length, int64_t offset, int& error) override;
    void munmap(void* address, size_t length) override;
    short poll(short events, int timeoutMs) override;

  private:
    LinuxVideoDevice(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
    const std::string path_;
    const int fd_;
};

}  // namespace livgm::drivers::l515
