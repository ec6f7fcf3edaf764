// SPDX-License-Identifier: MIT
#include "livgm/sync/fake_gpio_chip.hpp"
#include "livgm/core/stamp.hpp"

#include <fcntl.h>
#include <linux/gpio.h>
#include <unistd.h>

#include <ctime>

#include <optional>

namespace livgm::sync {
namespace {

bool selects(EdgeSelection edges, Edge edge) {
    return edges == EdgeSelection::Both || (edges == EdgeSelection::Rising) == (edge == Edge::Rising);
}

}  // namespace

class FakeOutputLine : public GpioOutputLine {
  public:
    FakeOutputLine(std::shared_ptr<FakeGpioChip> chip, unsigned offset) : chip_(std::move(chip)), offset_(offset) {}
    ~FakeOutputLine() override { chip_->release(offset_); }
    core::Status set(bool high) override {
        chip_->toggled(offset_, high);
        return core::Status::ok();
    }

  private:
    std::shared_ptr<FakeGpioChip> chip_;
    unsigned offset_;
};

class FakeEventLine : public GpioEventLine {
  public:
    FakeEventLine(std::shared_ptr<FakeGpioChip> chip, unsigned offset, int readFd)
        : chip_(std::move(chip)), offset_(offset), readFd_(readFd) {}
    ~FakeEventLine() override {
        chip_->release(offset_);
        close(readFd_);
    }
    int fd() const override { return readFd_; }

  private:
    std::shared_ptr<FakeGpioChip> chip_;
    unsigned offset_;
    int readFd_;
};

FakeGpioChip::~FakeGpioChip() {
    for (auto& [offset, watch] : watches_) close(watch.writeFd);
}

core::Status FakeGpioChip::claim(unsigned offset) {
    if (offset >= lines_) {
        return core::Status(core::StatusCode::InvalidInput, "gpio: " + name_ + " has lines 0 to " +
                                                                std::to_string(lines_ - 1) + ", not " + std::to_string(offset));
    }
    if (!requested_.insert(offset).second) {
        // The kernel's EBUSY, in the words strerror gives it.
        return core::Status(core::StatusCode::Unavailable,
                            "gpio: requesting line " + std::to_string(offset) + " of " + name_ + ": Device or resource busy");
    }
    return core::Status::ok();
}

core::Result<std::unique_ptr<GpioOutputLine>> FakeGpioChip::requestOutput(unsigned offset, const std::string&) {
    std::lock_guard lock(mutex_);
    if (auto s = claim(offset); !s.isOk()) return s;
    return std::unique_ptr<GpioOutputLine>(std::make_unique<FakeOutputLine>(shared_from_this(), offset));
}

core::Result<std::unique_ptr<GpioEventLine>> FakeGpioChip::requestEvents(unsigned offset, EdgeSelection edges,
                                                                         const std::string&) {
    std::lock_guard lock(mutex_);
    if (auto s = claim(offset); !s.isOk()) return s;
    int fds[2];
    if (pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0) {
        requested_.erase(offset);
        return core::Status(core::StatusCode::IoError, "gpio: fake event line: pipe failed");
    }
    watches_[offset] = {fds[1], edges};
    return std::unique_ptr<GpioEventLine>(std::make_unique<FakeEventLine>(shared_from_this(), offset, fds[0]));
}

bool FakeGpioChip::inject(unsigned offset, Edge edge, int64_t monotonicNs) {
    std::lock_guard lock(mutex_);
    const auto watch = watches_.find(offset);
    if (watch == watches_.end() || !selects(watch->second.edges, edge)) return false;
    gpioevent_data record{};
    record.timestamp = static_cast<__u64>(monotonicNs);
    record.id = edge == Edge::Rising ? GPIOEVENT_EVENT_RISING_EDGE : GPIOEVENT_EVENT_FALLING_EDGE;
    // A full pipe loses the event, as a full kernel FIFO does (the v1 uAPI has no sequence numbers).
    return write(watch->second.writeFd, &record, sizeof record) == static_cast<ssize_t>(sizeof record);
}

void FakeGpioChip::wire(unsigned from, unsigned to) {
    std::lock_guard lock(mutex_);
    wires_[from] = to;
}

void FakeGpioChip::onToggle(std::function<void(unsigned, const Toggle&)> listener) {
    std::lock_guard lock(mutex_);
    listener_ = std::move(listener);
}

std::vector<Toggle> FakeGpioChip::toggles(unsigned offset) const {
    std::lock_guard lock(mutex_);
    const auto it = toggles_.find(offset);
    return it == toggles_.end() ? std::vector<Toggle>{} : it->second;
}

void FakeGpioChip::toggled(unsigned offset, bool high) {
    const Toggle toggle{core::clockNowNs(CLOCK_REALTIME), core::clockNowNs(CLOCK_MONOTONIC), high};
    std::function<void(unsigned, const Toggle&)> listener;
    std::optional<unsigned> wiredTo;
    {
        std::lock_guard lock(mutex_);
        auto& history = toggles_[offset];
        const bool changed = history.empty() ? high : history.back().high != high;
        history.push_back(toggle);
        // A long simulated session keeps the most recent toggles only.
        if (history.size() > 100'000) history.erase(history.begin(), history.begin() + 50'000);
        if (!changed) return;
        listener = listener_;
        if (const auto w = wires_.find(offset); w != wires_.end()) wiredTo = w->second;
    }
    if (wiredTo) inject(*wiredTo, high ? Edge::Rising : Edge::Falling, toggle.monotonicNs);
    if (listener) listener(offset, toggle);
}

void FakeGpioChip::release(unsigned offset) {
    std::lock_guard lock(mutex_);
    requested_.erase(offset);
    if (const auto w = watches_.find(offset); w != watches_.end()) {
        close(w->second.writeFd);
        watches_.erase(w);
    }
}

}  // namespace livgm::sync
