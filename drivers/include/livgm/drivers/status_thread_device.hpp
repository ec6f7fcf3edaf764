// SPDX-License-Identifier: MIT
// StatusThreadDevice: the lifecycle a real driver with one I/O thread shares: start runs its
// loop on a thread, stop joins it and publishes a last status saying the device is no longer
// connected, and a status message (StatusT: a header and `connected`) goes out on the status
// topic at most once a second unless forced. The CAN IMU and the L515 streams build on it.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <thread>

#include "livgm/core/stamp.hpp"
#include "livgm/drivers/device.hpp"

namespace livgm::drivers {

template <typename StatusT>
class StatusThreadDevice : public Device {
  public:
    core::Status start() override {
        if (state_ != DeviceState::Configured) {
            return core::Status(core::StatusCode::Internal, name() + ": start needs configure");
        }
        stop_ = false;
        beforeRun();
        state_ = DeviceState::Running;
        thread_ = std::thread([this] { run(); });
        return core::Status::ok();
    }
    core::Status stop() override {
        stop_ = true;
        if (thread_.joinable()) thread_.join();
        if (state_ == DeviceState::Running) {
            {
                std::lock_guard lock(statusMutex_);
                status_.connected = false;
            }
            if (bus_) publishStatus(true);
            state_ = DeviceState::Configured;
        }
        return core::Status::ok();
    }
    DeviceState state() const override { return state_.load(); }
    StatusT status() const {
        std::lock_guard lock(statusMutex_);
        return status_;
    }

  protected:
    explicit StatusThreadDevice(std::string statusTopic) : statusTopic_(std::move(statusTopic)) {}
    // Derived destructors call stop() first, so the thread never runs into a half-destroyed object.
    ~StatusThreadDevice() override = default;

    // The I/O loop: runs until stop_ is set.
    virtual void run() = 0;
    // On the caller's thread, just before the loop starts.
    virtual void beforeRun() {}

    void publishStatus(bool force) {
        const auto now = std::chrono::steady_clock::now();
        if (!force && now - lastStatus_ < std::chrono::seconds(1)) return;
        lastStatus_ = now;
        auto message = std::make_shared<StatusT>(status());
        message->header.stamp = message->header.receiveTime = core::rigNow();
        bus_->publish({statusTopic_, std::move(message)});
    }

    const std::string statusTopic_;
    core::Bus* bus_ = nullptr;
    std::atomic<DeviceState> state_{DeviceState::Unconfigured};
    std::atomic<bool> stop_{false};
    mutable std::mutex statusMutex_;  // guards status_
    StatusT status_;

  private:
    std::thread thread_;
    std::chrono::steady_clock::time_point lastStatus_{};
};

}  // namespace livgm::drivers
