// SPDX-License-Identifier: MIT
// FakeCanBus: a CAN bus for machines whose kernel has no AF_CAN (no vcan either). A
// socketpair(AF_UNIX, SOCK_SEQPACKET) carries `struct can_frame` records one per datagram, as
// CAN_RAW delivers them, with the kernel's receive time (SO_TIMESTAMPNS works on AF_UNIX). The
// driver reads through transport(); a simulated device, or a test, writes on the bus side.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "can_transport.hpp"

namespace livgm::drivers::canimu {

class FakeCanBus : public std::enable_shared_from_this<FakeCanBus> {
  public:
    static core::Result<std::shared_ptr<FakeCanBus>> create(std::string name);
    ~FakeCanBus();

    // The driver's end. One transport per bus; it applies the receive filters in user space,
    // the way the kernel's CAN_RAW does.
    std::unique_ptr<CanTransport> transport();

    // The bus side. Writes never block; a full queue drops the frame, as a CAN controller's
    // receive FIFO would, and says so.
    core::Status send(const can_frame& frame);
    // An error frame (CAN_ERR_FLAG) of `errorClass` with its data bytes (linux/can/error.h).
    core::Status sendError(can_err_mask_t errorClass, const std::array<uint8_t, 8>& data = {});
    // Any bytes as one datagram, for the tests of what CAN_RAW never sends.
    core::Status sendRaw(const void* bytes, size_t size);
    // The adapter is unplugged: the driver's next read fails.
    void unplug();
    // Plugged back in: a fresh link, which the driver finds when it reopens.
    core::Status replug();
    uint64_t framesSent() const;

  private:
    FakeCanBus(std::string name, int driverEnd, int busEnd) : name_(std::move(name)), driverEnd_(driverEnd), busEnd_(busEnd) {}
    friend class FakeCanTransport;
    const std::string name_;
    std::atomic<int> driverEnd_;
    mutable std::mutex mutex_;  // guards busEnd_ against unplug
    int busEnd_;
    std::vector<int> retired_;  // driver ends of earlier links
    uint64_t sent_ = 0;
};

}  // namespace livgm::drivers::canimu
