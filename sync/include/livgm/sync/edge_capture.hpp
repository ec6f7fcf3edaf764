// SPDX-License-Identifier: MIT
// EdgeCapture: edges on GPIO input lines (the camera's exposure-active output, an external
// trigger board, a GPS receiver's PPS) as /sync/trigger events in rig time. The kernel stamps
// v1 line events in CLOCK_MONOTONIC (Linux 5.7 on), which is not rig time: the capture thread
// reads both clocks back to back every 100 ms, feeds those pairs to the event clock's model and
// maps every event through it, so an edge lands where CLOCK_REALTIME was when it happened even
// after chrony or PTP slewed or stepped the realtime clock.
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <thread>

#include "livgm/core/clock_model.hpp"
#include "livgm/core/messages.hpp"
#include "livgm/sync/gpio_chip.hpp"

namespace livgm::sync {

struct CaptureSpec {
    std::string line;
    unsigned offset = 0;
    EdgeSelection edges = EdgeSelection::Rising;
};

class EdgeCapture {
  public:
    using Publish = std::function<void(const core::TriggerEvent&)>;
    // `eventClock`: the model of the kernel's event clock against rig time ("gpio/<chip>").
    EdgeCapture(std::vector<CaptureSpec> specs, GpioChip& chip, std::shared_ptr<core::ClockModel> eventClock,
                Publish publish, int kernelClock = gpioEventClock());
    ~EdgeCapture();

    core::Status start();
    void stop();
    uint64_t captured() const { return captured_.load(); }
    std::string lastError() const;

  private:
    struct Watched {
        CaptureSpec spec;
        std::unique_ptr<GpioEventLine> events;
        uint32_t rising = 0, falling = 0;
    };
    void run();
    void observeClocks();
    void publishEvent(Watched& w, const LineEvent& e);

    std::vector<CaptureSpec> specs_;
    GpioChip& chip_;
    std::shared_ptr<core::ClockModel> eventClock_;
    const Publish publish_;
    const int kernelClock_;
    std::vector<Watched> watched_;
    int wakeFd_ = -1;
    std::thread thread_;
    std::atomic<bool> stop_{false};
    std::atomic<uint64_t> captured_{0};
    mutable std::mutex mutex_;
    std::string lastError_;
};

}  // namespace livgm::sync
