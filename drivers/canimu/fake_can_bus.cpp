// SPDX-License-Identifier: MIT
#include "fake_can_bus.hpp"

#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

namespace livgm::drivers::canimu {

using core::Status;
using core::StatusCode;

// The driver's end of a fake bus.
class FakeCanTransport final : public CanTransport {
  public:
    // Bound to the link of the moment: after a replug the driver reopens to reach the new one.
    explicit FakeCanTransport(std::shared_ptr<FakeCanBus> bus) : bus_(std::move(bus)), fd_(bus_->driverEnd_.load()) {}
    const std::string& name() const override { return bus_->name_; }
    int fd() const override { return fd_; }
    Status setFilters(const std::vector<can_filter>& filters, can_err_mask_t errorClasses) override {
        filters_ = filters, errorClasses_ = errorClasses;
        return Status::ok();
    }
    core::Result<std::optional<ReceivedCanFrame>> receive() override {
        while (true) {
            auto next = receiveTimestampedFrame(fd_, bus_->name_);
            if (!next.isOk() || !next.value()) return next;
            // The kernel filters before the socket's queue; frames that fail never show.
            if (canFilterAccepts(filters_, errorClasses_, next.value()->frame)) return next;
        }
    }

  private:
    std::shared_ptr<FakeCanBus> bus_;
    int fd_;
    // CAN_RAW's defaults: every data frame, no error frames.
    std::vector<can_filter> filters_{{0, 0}};
    can_err_mask_t errorClasses_ = 0;
};

namespace {

// A connected pair: [0] the driver's end (receive times on), [1] the bus side.
Status openLink(int fds[2]) {
    if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, fds) != 0)
        return Status(StatusCode::IoError, "fake CAN bus: socketpair: " + std::string(std::strerror(errno)));
    const int on = 1;
    if (::setsockopt(fds[0], SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
        ::close(fds[0]), ::close(fds[1]);
        return Status(StatusCode::IoError, "fake CAN bus: SO_TIMESTAMPNS: " + std::string(std::strerror(errno)));
    }
    // Room for about a second of a 3 kHz bus, as a host socket's default buffer holds.
    const int bytes = 1 << 20;
    (void)::setsockopt(fds[1], SOL_SOCKET, SO_SNDBUF, &bytes, sizeof bytes);
    (void)::setsockopt(fds[0], SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
    return Status::ok();
}

}  // namespace

core::Result<std::shared_ptr<FakeCanBus>> FakeCanBus::create(std::string name) {
    int fds[2];
    if (auto s = openLink(fds); !s.isOk()) return s;
    return std::shared_ptr<FakeCanBus>(new FakeCanBus(std::move(name), fds[0], fds[1]));
}

Status FakeCanBus::replug() {
    int fds[2];
    if (auto s = openLink(fds); !s.isOk()) return s;
    std::lock_guard lock(mutex_);
    if (busEnd_ >= 0) ::close(busEnd_);
    busEnd_ = fds[1];
    // The old driver end stays open (at EOF) until the bus goes: a reader may still hold it.
    retired_.push_back(driverEnd_.exchange(fds[0]));
    return Status::ok();
}

FakeCanBus::~FakeCanBus() {
    ::close(driverEnd_);
    for (int fd : retired_) ::close(fd);
    unplug();
}

std::unique_ptr<CanTransport> FakeCanBus::transport() {
    // The transport shares ownership, so the bus outlives whichever side stops first.
    return std::make_unique<FakeCanTransport>(shared_from_this());
}

Status FakeCanBus::sendRaw(const void* bytes, size_t size) {
    std::lock_guard lock(mutex_);
    if (busEnd_ < 0) return Status(StatusCode::Unavailable, name_ + ": unplugged");
    if (::send(busEnd_, bytes, size, MSG_DONTWAIT | MSG_NOSIGNAL) != static_cast<ssize_t>(size)) {
        return Status(StatusCode::IoError, name_ + ": frame dropped: " + std::strerror(errno));
    }
    ++sent_;
    return Status::ok();
}

Status FakeCanBus::send(const can_frame& frame) { return sendRaw(&frame, sizeof frame); }

Status FakeCanBus::sendError(can_err_mask_t errorClass, const std::array<uint8_t, 8>& data) {
    can_frame f{};
    f.can_id = CAN_ERR_FLAG | (errorClass & CAN_ERR_MASK);
    f.len = CAN_ERR_DLC;
    std::memcpy(f.data, data.data(), 8);
    return send(f);
}

void FakeCanBus::unplug() {
    std::lock_guard lock(mutex_);
    if (busEnd_ >= 0) ::close(busEnd_);
    busEnd_ = -1;
}

uint64_t FakeCanBus::framesSent() const {
    std::lock_guard lock(mutex_);
    return sent_;
}

}  // namespace livgm::drivers::canimu
