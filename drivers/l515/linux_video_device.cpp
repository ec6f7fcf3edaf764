// SPDX-License-Identifier: MIT
#include "linux_video_device.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace livgm::drivers::l515 {

std::string errnoText(int error) {
    const char* name = error == EINVAL   ? "EINVAL"
                       : error == EBUSY  ? "EBUSY"
                       : error == EAGAIN ? "EAGAIN"
                       : error == ENODEV ? "ENODEV"
                       : error == ENOENT ? "ENOENT"
                       : error == EACCES ? "EACCES"
                       : error == EIO    ? "EIO"
                       : error == ENOMEM ? "ENOMEM"
                       : error == ENOTTY ? "ENOTTY"
                                         : "errno";
    return std::string(name) + " (" + std::strerror(error) + ")";
}

core::Result<std::unique_ptr<VideoDevice>> LinuxVideoDevice::open(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        const int error = errno;
        if (error == ENOENT || error == ENODEV || error == ENXIO) {
            return core::Status(core::StatusCode::NotFound, path + ": no such video node (" + errnoText(error) +
                                                                "): is the camera plugged in?");
        }
        return core::Status(core::StatusCode::IoError,
                            path + ": cannot open (" + errnoText(error) +
                                "): the user needs the 'video' group (udev/99-livgm.rules)");
    }
    return std::unique_ptr<VideoDevice>(new LinuxVideoDevice(path, fd));
}

LinuxVideoDevice::~LinuxVideoDevice() { ::close(fd_); }

int LinuxVideoDevice::ioctl(unsigned long request, void* argument) {
    for (;;) {
        if (::ioctl(fd_, request, argument) == 0) return 0;
        if (errno != EINTR) return errno;
    }
}

void* LinuxVideoDevice::mmap(size_t length, int64_t offset, int& error) {
    void* address = ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, static_cast<off_t>(offset));
    if (address == MAP_FAILED) {
        error = errno;
        return nullptr;
    }
    return address;
}

void LinuxVideoDevice::munmap(void* address, size_t length) { ::munmap(address, length); }

short LinuxVideoDevice::poll(short events, int timeoutMs) {
    pollfd p{fd_, events, 0};
    for (;;) {
        const int rc = ::poll(&p, 1, timeoutMs);
        if (rc > 0) return p.revents;
        if (rc == 0) return 0;
        if (errno != EINTR) return POLLERR;
    }
}

}  // namespace livgm::drivers::l515
