// SPDX-License-Identifier: MIT
#include "livgm/drivers/periodic_device.hpp"

#include <cmath>

namespace livgm::drivers {

using core::Status;
using core::StatusCode;

core::Duration periodOf(double rateHz) {
    return core::Duration(static_cast<int64_t>(std::llround(1e9 / rateHz)));
}

PeriodicDevice::PeriodicDevice(std::string name, core::Duration period, core::Stamp gridOrigin)
    : name_(std::move(name)), period_(period), gridOrigin_(gridOrigin) {}

PeriodicDevice::~PeriodicDevice() { (void)stop(); }

Status PeriodicDevice::configure(core::Bus& bus) {
    if (state_ == DeviceState::Running) {
        return Status(StatusCode::Internal, name_ + ": configure while running; stop it first");
    }
    bus_ = &bus;
    state_ = DeviceState::Configured;
    return Status::ok();
}

Status PeriodicDevice::start() {
    if (state_ != DeviceState::Configured) {
        return Status(StatusCode::Internal, name_ + ": start needs a configured device");
    }
    stopRequested_ = false;
    state_ = DeviceState::Running;
    thread_ = std::thread([this] { run(); });
    return Status::ok();
}

Status PeriodicDevice::produceAt(core::Stamp stamp) {
    if (state_ != DeviceState::Configured) {
        return Status(StatusCode::Internal,
                      name_ + ": produceAt needs a configured, stopped device");
    }
    offline_ = true;
    produce(stamp);
    return Status::ok();
}

core::Stamp PeriodicDevice::receiveTimeFor(core::Stamp stamp) const {
    return offline_ ? stamp + completionDelay() : core::rigNow();
}

Status PeriodicDevice::stop() {
    {
        std::lock_guard lock(mutex_);
        stopRequested_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (state_ == DeviceState::Running) state_ = DeviceState::Configured;
    return Status::ok();
}

void PeriodicDevice::run() {
    // Samples sit on the grid origin + k·period, like a device clock that never drifts. The
    // first is the next grid point after now, so every device of a rig shares one time base.
    const core::Stamp now = core::rigNow();
    int64_t k = (now - gridOrigin_).count() / period_.count() + 1;
    const auto steadyStart = std::chrono::steady_clock::now();
    const core::Stamp firstStamp = gridOrigin_ + period_ * k;
    const auto untilFirst = firstStamp - now;
    while (true) {
        const core::Stamp stamp = gridOrigin_ + period_ * k;
        const auto due = steadyStart + untilFirst + (stamp - firstStamp) + completionDelay();
        {
            std::unique_lock lock(mutex_);
            if (wake_.wait_until(lock, due, [&] { return stopRequested_; })) return;
        }
        produce(stamp);
        ++k;
    }
}

}  // namespace livgm::drivers
