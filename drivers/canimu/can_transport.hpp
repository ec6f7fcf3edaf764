// SPDX-License-Identifier: MIT
// CanTransport: where a CAN driver's frames come from. The real one is a SocketCAN raw socket
// (socketcan_transport.hpp); the fake carries the same `struct can_frame` records over a
// socketpair for machines without AF_CAN (fake_can_bus.hpp). Both deliver one 16-byte frame per
// read with its kernel receive time, and apply the receive filters as CAN_RAW does.
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "livgm/core/status.hpp"

namespace livgm::drivers::canimu {

struct ReceivedCanFrame {
    can_frame frame{};
    int64_t receiveTimeNs = 0;  // the kernel's receive time, CLOCK_REALTIME; 0 when it gave none
};

class CanTransport {
  public:
    virtual ~CanTransport() = default;
    // The interface, as messages name it ("can0").
    virtual const std::string& name() const = 0;
    // For poll(): readable when a frame waits.
    virtual int fd() const = 0;
    // Only frames matching one of `filters` (CAN_RAW_FILTER semantics) and error frames of the
    // classes in `errorClasses` (CAN_RAW_ERR_FILTER) reach receive().
    virtual core::Status setFilters(const std::vector<can_filter>& filters, can_err_mask_t errorClasses) = 0;
    // Non-blocking: the next frame, or empty when none waits. Corrupt: one unusable datagram
    // (read on). IoError: the interface is gone (unplugged, taken down): the caller reopens.
    virtual core::Result<std::optional<ReceivedCanFrame>> receive() = 0;
};

// Whether CAN_RAW would deliver `frame` to a socket with these filters.
bool canFilterAccepts(const std::vector<can_filter>& filters, can_err_mask_t errorClasses,
                      const can_frame& frame);

// One recvmsg() of a 16-byte frame with its SCM_TIMESTAMPNS receive time, on a non-blocking
// socket that has SO_TIMESTAMPNS set. Empty on EAGAIN. Errors: Corrupt for a datagram that is
// not one classic CAN frame (count it, read on); IoError for a gone interface or closed peer.
core::Result<std::optional<ReceivedCanFrame>> receiveTimestampedFrame(int fd, const std::string& name);

}  // namespace livgm::drivers::canimu
