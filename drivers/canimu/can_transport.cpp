// SPDX-License-Identifier: MIT
#include "can_transport.hpp"

#include <sys/socket.h>

#include <cerrno>
#include <cstring>

namespace livgm::drivers::canimu {

using core::Status;
using core::StatusCode;

bool canFilterAccepts(const std::vector<can_filter>& filters, can_err_mask_t errorClasses,
                      const can_frame& frame) {
    if (frame.can_id & CAN_ERR_FLAG) return (frame.can_id & CAN_ERR_MASK & errorClasses) != 0;
    for (const can_filter& f : filters) {
        const bool match = ((frame.can_id ^ f.can_id) & f.can_mask & ~CAN_INV_FILTER) == 0;
        if (match != ((f.can_id & CAN_INV_FILTER) != 0)) return true;
    }
    return false;
}

core::Result<std::optional<ReceivedCanFrame>> receiveTimestampedFrame(int fd, const std::string& name) {
    ReceivedCanFrame out;
    // One byte more than a frame, so that anything larger (a CAN FD frame) shows as too long.
    uint8_t buffer[sizeof(can_frame) + 1];
    iovec iov{buffer, sizeof buffer};
    alignas(cmsghdr) uint8_t control[CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_iov = &iov, msg.msg_iovlen = 1;
    msg.msg_control = control, msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd, &msg, MSG_DONTWAIT);
    if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return std::optional<ReceivedCanFrame>();
        return Status(StatusCode::IoError, name + ": reading a frame failed: " + std::strerror(errno) +
                                               " (is the interface up? `ip -details link show " + name + "`)");
    }
    if (n == 0) return Status(StatusCode::IoError, name + ": the bus went away");
    if (static_cast<size_t>(n) != sizeof(can_frame) || (msg.msg_flags & MSG_TRUNC)) {
        return Status(StatusCode::Corrupt, name + ": a " + std::to_string(n) +
                                                    "-byte datagram is not a classic CAN frame (16 bytes)");
    }
    std::memcpy(&out.frame, buffer, sizeof(can_frame));
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
            timespec ts;
            std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
            out.receiveTimeNs = static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
        }
    }
    return std::optional<ReceivedCanFrame>(out);
}

}  // namespace livgm::drivers::canimu
