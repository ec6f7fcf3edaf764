// SPDX-License-Identifier: MIT
// ServiceNotifier: talks to systemd when the recorder runs as a Type=notify service. READY once
// the devices are up, STATUS with the live status line, WATCHDOG while the writer makes
// progress (a hung disk stops the pings, and systemd restarts the service), STOPPING at the end.
// Outside systemd (no NOTIFY_SOCKET) every call does nothing.
#pragma once

#include <chrono>
#include <string>

#include "livgm/core/stamp.hpp"

namespace livgm::recorder {

class ServiceNotifier {
  public:
    ServiceNotifier();

    bool underSystemd() const { return underSystemd_; }
    // The interval systemd expects pings at (WatchdogSec); zero when it does not watch.
    core::Duration watchdogTimeout() const { return watchdogTimeout_; }

    void ready(const std::string& status);
    void status(const std::string& status);
    void stopping(const std::string& status);
    // Call often. Pings at twice the rate systemd asks for, but only while `writerHealthy`:
    // a stalled writer must look dead to systemd, not alive.
    void tick(bool writerHealthy);

  private:
    void send(const std::string& state);

    bool underSystemd_ = false;
    core::Duration watchdogTimeout_{0};
    std::chrono::steady_clock::time_point lastPing_{};
};

}  // namespace livgm::recorder
