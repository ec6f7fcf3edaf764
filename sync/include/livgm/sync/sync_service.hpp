// SPDX-License-Identifier: MIT
// SyncService: time as a service for the rig (DESIGN.md §4). It owns the GPIO chip, the edge
// generator (camera trigger, PPS, GPRMC), the edge capture, the device clocks and the PTP
// watch, publishes /sync/trigger for every edge and /sync/status once a second, and hands
// drivers their clock models and the camera's trigger matcher (it is their ClockProvider).
// `livgm syncd` runs it alone; `livgm record` runs it in-process when the rig file has `sync:`,
// and then a rig file without `sync:` still gets the clock models.
#pragma once

#include <atomic>
#include <condition_variable>
#include <thread>

#include "livgm/core/bus.hpp"
#include "livgm/core/sync_description.hpp"
#include "livgm/sync/clock_board.hpp"
#include "livgm/sync/edge_capture.hpp"
#include "livgm/sync/edge_faults.hpp"
#include "livgm/sync/edge_generator.hpp"
#include "livgm/sync/fake_gpio_chip.hpp"
#include "livgm/sync/ptp_monitor.hpp"
#include "livgm/sync/trigger_matcher.hpp"

namespace livgm::sync {

class SyncService : public core::ClockProvider {
  public:
    // Opens the chip the description names (refusing, with the reason, one that is not there).
    static core::Result<std::unique_ptr<SyncService>> create(const core::SyncDescription& description);
    ~SyncService() override;

    // Requests the lines and starts the threads; `bus` is borrowed until stop().
    core::Status start(core::Bus& bus);
    void stop();

    std::shared_ptr<core::ClockModel> clockFor(const std::string& name) override { return clocks_.clockFor(name); }
    std::shared_ptr<core::ExposureMatcher> exposureMatcher() override { return matcher_; }
    // With the fake chip: its camera trigger output, as the simulated camera's input.
    bool connectCameraTriggerInput(std::function<void(core::Stamp)> onRise) override;

    core::SyncStatus status() const;
    // The fake chip of a rig with `gpio_chip: fake` (the simulated rig, the tests); null otherwise.
    FakeGpioChip* fakeChip() const { return fake_.get(); }

  private:
    explicit SyncService(core::SyncDescription description) : description_(std::move(description)) {}
    void publishEdge(const core::TriggerEvent& event);
    void publishOne(const core::TriggerEvent& event);
    void runStatus();

    const core::SyncDescription description_;
    std::shared_ptr<FakeGpioChip> fake_;
    std::unique_ptr<GpioChip> chip_;  // the libgpiod chip, when not fake
    GpioChip* activeChip_ = nullptr;
    ClockBoard clocks_;
    std::shared_ptr<TriggerMatcher> matcher_;
    std::unique_ptr<EdgeFaults> faults_;  // the camera trigger's, with `fake_faults`
    std::unique_ptr<EdgeGenerator> generator_;
    std::unique_ptr<EdgeCapture> capture_;
    std::unique_ptr<PtpMonitor> ptp_;
    core::Bus* bus_ = nullptr;
    std::thread statusThread_;
    mutable std::mutex mutex_;
    std::condition_variable wake_;
    bool stopping_ = false;
    PtpState ptpState_;
};

}  // namespace livgm::sync
