// SPDX-License-Identifier: MIT
// livgm doctor --rig FILE: a rig's checks before a session, in plain words. The devices (the
// LiDAR's broadcast, the cameras, the CAN interface and its bitrate, the GPIO chip and serial
// port), the storage against the rig's data rate, the clock (ptp4l's state, else NTP), and the
// recorder service. Exit 0 only when every required check passes; warnings do not fail.
#include <sys/statvfs.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "livgm/core/command_output.hpp"
#include "livgm/core/json_writer.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/core/unit_text.hpp"
#include "livgm/drivers/device_probe.hpp"
#include "livgm/sync/ptp_monitor.hpp"

namespace livgm::apps {
namespace {

using drivers::ProbeResult;
using Level = ProbeResult::Level;

struct DoctorArgs {
    std::string rigFile;
    std::string out = "/var/lib/livgm/sessions";
    std::string wait = "3s";
    double minMinutes = 30;
    bool json = false;
};

// What the rig writes, as CDR payload: the README's stream sizes (points of 22 bytes, images at
// their pixel size, IMU and status messages of about 316 bytes).
double dataRateBytesPerSecond(const core::RigDescription& rig) {
    double rate = 0;
    for (const auto& l : rig.lidars) {
        const int returns = l.livox.returnMode == "dual" ? 2 : l.livox.returnMode == "triple" ? 3 : 1;
        rate += l.pointsPerSecond * returns * 22;
        if (l.driver == "livox" && l.livox.imu) rate += 200 * 316;
    }
    for (const auto& i : rig.imus) rate += i.rateHz * 316;
    for (const auto& c : rig.cameras) {
        const double bytesPerPixel = c.encoding == "rgb8" ? 3 : c.encoding == "16UC1" ? 2 : 1;
        rate += c.width * c.height * bytesPerPixel * c.rateHz;
    }
    return rate;
}

ProbeResult storage(const DoctorArgs& a, const core::RigDescription& rig) {
    // The folder the sessions go to, or the nearest folder above it that exists.
    std::filesystem::path where = a.out;
    std::error_code ec;
    while (!where.empty() && !std::filesystem::exists(where, ec)) where = where.parent_path();
    if (where.empty()) where = ".";
    struct statvfs fs {};
    if (::statvfs(where.c_str(), &fs) != 0)
        return {"storage", Level::Failed, "cannot read the free space of " + where.string()};
    if (::access(where.c_str(), W_OK) != 0)
        return {"storage", Level::Failed, where.string() + " is not writable by this user (the services run as livgm)"};
    const double free = static_cast<double>(fs.f_bavail) * fs.f_frsize;
    const double rate = dataRateBytesPerSecond(rig);
    const double minutes = rate > 0 ? free / rate / 60 : 1e9;
    char text[256];
    std::snprintf(text, sizeof text, "%s: %.1f GB free, %.0f minutes at the rig's %.1f MB/s", where.c_str(), free / 1e9,
                  minutes, rate / 1e6);
    if (minutes < a.minMinutes)
        return {"storage", Level::Failed, std::string(text) + ", under the " + std::to_string(int(a.minMinutes)) +
                                              " wanted: copy sessions off and delete them"};
    return {"storage", Level::Ok, text};
}

ProbeResult clock(const core::RigDescription& rig) {
    if (rig.sync.ptp.enabled) {
        sync::PtpMonitorSpec spec;
        spec.udsPath = rig.sync.ptp.uds, spec.pmc = rig.sync.ptp.pmc, spec.offsetLimitNs = rig.sync.ptp.offsetLimitNs;
        const sync::PtpState s = sync::PtpMonitor(spec).poll();
        if (!s.reachable)
            return {"clock", Level::Failed, "ptp4l does not answer on " + spec.udsPath + ": systemctl status ptp4l@lidar0"};
        if (!s.problem.empty()) return {"clock", Level::Warning, "ptp4l " + s.portState + ": " + s.problem};
        return {"clock", Level::Ok, "ptp4l " + s.portState};
    }
    const std::string synced = core::commandOutput("timedatectl show -p NTPSynchronized --value 2>/dev/null");
    if (synced == "yes") return {"clock", Level::Ok, "the system clock is synchronised (NTP)"};
    return {"clock", Level::Warning,
            "the system clock is not known to be synchronised" + (synced.empty() ? std::string(" (no timedatectl)") : "") +
                ": stamps are consistent but their absolute time may be off"};
}

ProbeResult service() {
    if (!std::filesystem::exists("/run/systemd/system"))
        return {"service", Level::Skipped, "systemd is not running here"};
    const std::string state = core::commandOutput("systemctl is-active livgm-record.service 2>/dev/null");
    if (state == "active")
        return {"service", Level::Warning, "livgm-record is recording now: it holds the devices (systemctl stop livgm-record)"};
    if (state == "failed")
        return {"service", Level::Warning, "livgm-record failed last time: journalctl -u livgm-record -n 50"};
    return {"service", Level::Ok, "livgm-record is " + (state.empty() ? std::string("not installed") : state)};
}

int runDoctor(const DoctorArgs& a) {
    const auto wait = core::parseDuration(a.wait);
    if (!wait.isOk()) {
        std::cerr << "livgm doctor: --wait: " << wait.status().message() << "\n";
        return 2;
    }
    const auto rig = core::loadRigDescription(a.rigFile);
    if (!rig.isOk()) {
        std::cerr << "livgm doctor: " << rig.status().message() << "\n";
        return 2;
    }
    std::vector<ProbeResult> results =
        drivers::probeRigDevices(rig.value(), std::chrono::duration_cast<std::chrono::milliseconds>(wait.value()));
    results.push_back(storage(a, rig.value()));
    results.push_back(clock(rig.value()));
    results.push_back(service());
    bool healthy = true;
    for (const auto& r : results) healthy = healthy && r.level != Level::Failed;
    if (a.json) {
        core::JsonWriter j;
        j.beginObject().field("rig", rig->name).field("healthy", healthy).key("checks").beginArray();
        for (const auto& r : results)
            j.beginObject().field("check", r.check).field("level", drivers::toString(r.level)).field("detail", r.detail).endObject();
        j.endArray().endObject();
        std::cout << j.str() << "\n";
    } else {
        for (const auto& r : results) std::printf("%-4s  %-16s %s\n", drivers::toString(r.level), r.check.c_str(), r.detail.c_str());
        std::printf("%s\n", healthy ? "the rig is ready" : "the rig is NOT ready: fix what FAIL says");
    }
    return healthy ? 0 : 1;
}

}  // namespace

Command addDoctorCommand(CLI::App& app) {
    auto a = std::make_shared<DoctorArgs>();
    app.add_option("--rig", a->rigFile, "The rig description to check")->required()->check(CLI::ExistingFile);
    app.add_option("--out", a->out, "Where the sessions will go (its free space is checked)")->capture_default_str();
    app.add_option("--wait", a->wait, "How long to listen for each LiDAR's broadcast")->capture_default_str();
    app.add_option("--min-minutes", a->minMinutes, "Recording time the free space must hold")
        ->check(CLI::Range(0.0, 100000.0))
        ->capture_default_str();
    app.add_flag("--json", a->json, "Print the checks as JSON");
    app.footer("Exit code: 0 every required check passed, 1 one failed, 2 bad input.");
    return [a] { return runDoctor(*a); };
}

}  // namespace livgm::apps
