// SPDX-License-Identifier: MIT
// SocketCanTransport: a CAN_RAW socket bound to one interface, non-blocking, with the kernel's
// receive time of every frame (SO_TIMESTAMPNS) and kernel-side receive filters.
#pragma once

#include <memory>

#include "can_transport.hpp"

namespace livgm::drivers::canimu {

class SocketCanTransport final : public CanTransport {
  public:
    // Fails with a message that says what to check: no AF_CAN in the kernel, no such
    // interface, the interface down.
    static core::Result<std::unique_ptr<CanTransport>> open(const std::string& interface);
    ~SocketCanTransport() override;

    const std::string& name() const override { return name_; }
    int fd() const override { return fd_; }
    core::Status setFilters(const std::vector<can_filter>& filters, can_err_mask_t errorClasses) override;
    core::Result<std::optional<ReceivedCanFrame>> receive() override;

  private:
    SocketCanTransport(std::string name, int fd) : name_(std::move(name)), fd_(fd) {}
    std::string name_;
    int fd_;
};

}  // namespace livgm::drivers::canimu
