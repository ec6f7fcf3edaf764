// SPDX-License-Identifier: MIT
#include "socketcan_transport.hpp"

#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace livgm::drivers::canimu {

using core::Status;
using core::StatusCode;

core::Result<std::unique_ptr<CanTransport>> SocketCanTransport::open(const std::string& interface) {
    const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        if (errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT) {
            return Status(StatusCode::Unavailable,
                          "this kernel has no SocketCAN (AF_CAN): load the can and can_raw modules "
                          "(modprobe can_raw) or use the rig file's simulated CAN IMU");
        }
        return Status(StatusCode::IoError, std::string("CAN socket: ") + std::strerror(errno));
    }
    auto transport = std::unique_ptr<SocketCanTransport>(new SocketCanTransport(interface, fd));
    const unsigned index = ::if_nametoindex(interface.c_str());
    if (index == 0) {
        return Status(StatusCode::Unavailable,
                      "no network interface '" + interface +
                          "': is the CAN adapter plugged in, and named so by the udev rules? (`ip link show`)");
    }
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = static_cast<int>(index);
    if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
        return Status(StatusCode::IoError, interface + ": bind: " + std::strerror(errno));
    }
    const int on = 1;
    if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
        return Status(StatusCode::IoError, interface + ": SO_TIMESTAMPNS: " + std::strerror(errno));
    }
    return std::unique_ptr<CanTransport>(std::move(transport));
}

SocketCanTransport::~SocketCanTransport() { ::close(fd_); }

Status SocketCanTransport::setFilters(const std::vector<can_filter>& filters, can_err_mask_t errorClasses) {
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0 ||
        ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errorClasses, sizeof errorClasses) != 0) {
        return Status(StatusCode::IoError, name_ + ": setting the receive filters: " + std::strerror(errno));
    }
    return Status::ok();
}

core::Result<std::optional<ReceivedCanFrame>> SocketCanTransport::receive() {
    return receiveTimestampedFrame(fd_, name_);
}

}  // namespace livgm::drivers::canimu
