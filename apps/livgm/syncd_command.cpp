// SPDX-License-Identifier: MIT
// livgm syncd: the sync service of a rig file's `sync:` section on its own (systemd unit
// livgm-syncd.service): the camera trigger and PPS on their GPIO lines, GPRMC on the serial
// port, edge capture and the PTP watch, with a status line every few seconds (or --json lines)
// and systemd's READY, STATUS and WATCHDOG. `livgm record` runs the same service in-process.
#include <csignal>
#include <iostream>
#include <thread>

#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/core/unit_text.hpp"
#include "livgm/recorder/service_notifier.hpp"
#include "livgm/sync/sync_service.hpp"
#include "sync_status_text.hpp"

namespace livgm::apps {
namespace {

volatile std::sig_atomic_t gStop = 0;

struct SyncdArgs {
    std::string rigFile;
    std::string duration = "0";
    std::string every = "5s";
    bool json = false;
};

int runSyncd(const SyncdArgs& a) {
    const auto duration = core::parseDuration(a.duration);
    const auto every = core::parseDuration(a.every);
    if (!duration.isOk() || !every.isOk()) {
        std::cerr << "livgm syncd: " << (duration.isOk() ? "--status-every: " + every.status().message()
                                                       : "--duration: " + duration.status().message())
                  << "\n";
        return 2;
    }
    const auto rig = core::loadRigDescription(a.rigFile);
    if (!rig.isOk()) {
        std::cerr << "livgm syncd: " << rig.status().message() << "\n";
        return 2;
    }
    if (!rig->sync.enabled) {
        std::cerr << "livgm syncd: " << a.rigFile
                  << " has no sync: section (lines for the camera trigger, the PPS, captures, ptp); see hw/rigs/\n";
        return 2;
    }
    auto service = sync::SyncService::create(rig->sync);
    if (!service.isOk()) {
        std::cerr << "livgm syncd: " << a.rigFile << ": sync: " << service.status().message() << "\n";
        return service.status().code() == core::StatusCode::InvalidInput ? 2 : 1;
    }
    core::Bus bus;
    auto statuses = bus.subscribe("syncd", 1024);
    if (auto s = service.value()->start(bus); !s.isOk()) {
        std::cerr << "livgm syncd: " << s.message() << "\n";
        return s.code() == core::StatusCode::InvalidInput ? 2 : 1;
    }
    std::signal(SIGINT, [](int) { gStop = 1; });
    std::signal(SIGTERM, [](int) { gStop = 1; });
    recorder::ServiceNotifier notifier;
    notifier.ready("sync service up");
    spdlog::info("syncd: {} running{}", a.rigFile, duration->count() ? "" : " until SIGTERM");
    const auto deadline = std::chrono::steady_clock::now() + duration.value();
    auto nextLine = std::chrono::steady_clock::now() + every.value();
    core::SyncStatus last;
    while (!gStop && (duration->count() == 0 || std::chrono::steady_clock::now() < deadline)) {
        while (auto m = statuses->pop(std::chrono::milliseconds(0))) {
            if (const auto* s = std::get_if<std::shared_ptr<const core::SyncStatus>>(&m->payload)) last = **s;
        }
        notifier.tick(true);
        if (std::chrono::steady_clock::now() >= nextLine) {
            nextLine += every.value();
            const std::string line = syncStatusLine(last);
            notifier.status(line);
            if (a.json) std::cout << syncStatusJson(last) << std::endl;
            else std::cout << "syncd: " << line << std::endl;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    notifier.stopping("stopping");
    service.value()->stop();
    const auto final = service.value()->status();
    if (a.json) std::cout << syncStatusJson(final) << std::endl;
    else std::cout << "syncd: stopped: " << syncStatusLine(final) << std::endl;
    return 0;
}

}  // namespace

Command addSyncdCommand(CLI::App& app) {
    auto a = std::make_shared<SyncdArgs>();
    app.add_option("--rig", a->rigFile, "Rig description with a sync: section")->required();
    app.add_option("--duration", a->duration, "How long to run: 10s, 5m, ... (0: until SIGTERM)");
    app.add_option("--status-every", a->every, "How often to print the status line");
    app.add_flag("--json", a->json, "One JSON object per status instead of text lines");
    app.footer(
        "Drives the rig file's sync: lines (camera_trigger, pps, gprmc), captures its input lines "
        "and reads ptp4l through pmc. Under systemd (Type=notify) it reports READY, STATUS and "
        "WATCHDOG. `livgm record` runs the same service in-process for a rig with sync:.");
    return [a] { return runSyncd(*a); };
}

}  // namespace livgm::apps
