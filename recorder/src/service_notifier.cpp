// SPDX-License-Identifier: MIT
#include "livgm/recorder/service_notifier.hpp"

#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

#include <cstdlib>
#include <cstring>

namespace livgm::recorder {

ServiceNotifier::ServiceNotifier() {
    underSystemd_ = std::getenv("NOTIFY_SOCKET") != nullptr;
    uint64_t usec = 0;
    // 0 = unset on purpose: the variables stay for child processes that are not ours to ping.
    if (sd_watchdog_enabled(0, &usec) > 0) watchdogTimeout_ = std::chrono::microseconds(usec);
}

void ServiceNotifier::send(const std::string& state) {
    if (!underSystemd_) return;
    if (const int r = sd_notify(0, state.c_str()); r < 0) {
        spdlog::warn("systemd notify failed: {}", std::strerror(-r));
    }
}

void ServiceNotifier::ready(const std::string& status) { send("READY=1\nSTATUS=" + status); }

void ServiceNotifier::status(const std::string& status) { send("STATUS=" + status); }

void ServiceNotifier::stopping(const std::string& status) { send("STOPPING=1\nSTATUS=" + status); }

void ServiceNotifier::tick(bool writerHealthy) {
    if (watchdogTimeout_.count() == 0 || !writerHealthy) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - lastPing_ < watchdogTimeout_ / 2) return;
    lastPing_ = now;
    send("WATCHDOG=1");
}

}  // namespace livgm::recorder
