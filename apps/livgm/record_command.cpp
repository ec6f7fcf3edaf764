// SPDX-License-Identifier: MIT
// livgm record: bring up the rig's devices, record every topic until the duration ends or a
// signal arrives, then close the log and write session.json.
#include <spdlog/spdlog.h>

#include <csignal>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "livgm/core/duration_text.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/drivers/device_factory.hpp"
#include "livgm/recorder/recorder.hpp"
#include "livgm/recorder/session.hpp"
#include "livgm/version.hpp"

namespace livgm::apps {
namespace {

volatile std::sig_atomic_t gStopSignal = 0;
void onStopSignal(int signal) { gStopSignal = signal; }

struct RecordOptions {
    std::string rig;
    std::string duration = "0";
    std::string out = "out";
    std::string compression = "zstd";
    size_t queueCapacity = 4096;
};

// What a recording needs, checked before anything touches the disk.
struct Inputs {
    core::RigDescription rig;
    core::Duration duration{};
    recorder::Compression compression = recorder::Compression::Zstd;
    std::vector<std::unique_ptr<drivers::Device>> devices;
};

// Returns the error to print, or empty when every input is good.
std::string loadInputs(const RecordOptions& options, Inputs& in) {
    auto rig = core::loadRigDescription(options.rig);
    if (!rig.isOk()) return rig.status().message();
    in.rig = std::move(rig).value();
    auto duration = core::parseDuration(options.duration);
    if (!duration.isOk()) return "--duration: " + duration.status().message();
    in.duration = duration.value();
    if (!recorder::compressionFromName(options.compression, in.compression)) {
        return "--compression: '" + options.compression + "' is not one of zstd, lz4, none";
    }
    auto devices = drivers::createDevices(in.rig);
    if (!devices.isOk()) return devices.status().message();
    in.devices = std::move(devices).value();
    return "";
}

// Brings the devices up and waits for the end of the recording; returns why it ended.
std::string runDevices(Inputs& in, core::Bus& bus, const std::string& sessionDir) {
    for (auto& device : in.devices) {
        core::Status s = device->configure(bus);
        if (s.isOk()) s = device->start();
        if (!s.isOk()) {
            spdlog::error("{}: {}", device->name(), s.message());
            return "error: " + device->name() + ": " + s.message();
        }
    }
    spdlog::info("recording {} into {}{}", in.rig.name, sessionDir,
                 in.duration.count() > 0 ? "" : " until Ctrl-C");
    std::signal(SIGINT, onStopSignal);
    std::signal(SIGTERM, onStopSignal);
    const auto deadline = std::chrono::steady_clock::now() + in.duration;
    while (!gStopSignal &&
           (in.duration.count() == 0 || std::chrono::steady_clock::now() < deadline)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return gStopSignal ? "signal " + std::to_string(gStopSignal) : "duration reached";
}

int record(const RecordOptions& options) {
    Inputs in;
    if (const std::string error = loadInputs(options, in); !error.empty()) {
        std::cerr << "livgm record: " << error << "\n";
        return 2;
    }
    const core::Stamp start = core::rigNow();
    auto dir = recorder::createSessionDir(options.out, in.rig.name, options.rig, start);
    if (!dir.isOk()) {
        std::cerr << "livgm record: " << dir.status().message() << "\n";
        return 1;
    }
    core::Bus bus;
    recorder::RecorderOptions recorderOptions;
    recorderOptions.path = dir.value() + "/" + recorder::logFileName(0);
    recorderOptions.mcap.compression = in.compression;
    recorderOptions.mcap.library = "livgm " LIVGM_VERSION;
    auto recorder =
        recorder::Recorder::open(recorderOptions, bus.subscribe("recorder", options.queueCapacity));
    if (!recorder.isOk()) {
        std::cerr << "livgm record: " << recorder.status().message() << "\n";
        return 1;
    }
    recorder.value()->start();
    const std::string stopReason = runDevices(in, bus, dir.value());

    recorder::SessionReport report;
    // Stop in reverse order: a driver says goodbye to its device (stop sampling) before a
    // simulated device it depends on goes away.
    for (auto it = in.devices.rbegin(); it != in.devices.rend(); ++it) (void)(*it)->stop();
    for (auto& device : in.devices) {
        report.devices.push_back({device->name(), drivers::toString(device->state()),
                                  device->counters(), device->lastError()});
    }
    bus.close();
    const core::Status written = recorder.value()->finish();
    report.softwareVersion = LIVGM_VERSION;
    report.rigName = in.rig.name;
    report.rigFile = options.rig;
    report.start = start;
    report.stop = core::rigNow();
    report.stopReason = stopReason;
    report.logFiles = {recorder::logFileName(0)};
    report.recorder = recorder.value()->counters();
    for (const auto& s : bus.subscriberCounters()) report.busDrops += s.dropped;
    report.health =
        written.isOk() ? (report.busDrops ? "dropped messages" : "ok") : written.message();
    if (auto s = recorder::writeSessionJson(dir.value() + "/session.json", report); !s.isOk()) {
        spdlog::error("{}", s.message());
    }
    spdlog::info("{} messages in {} ({} bytes), {} dropped", report.recorder.messagesWritten,
                 recorderOptions.path, report.recorder.fileBytes, report.busDrops);
    std::cout << recorderOptions.path << "\n";
    if (!written.isOk()) {
        std::cerr << "livgm record: " << written.message() << "\n";
        return 1;
    }
    return stopReason.rfind("error", 0) == 0 ? 1 : 0;
}

}  // namespace

Command addRecordCommand(CLI::App& app) {
    auto options = std::make_shared<RecordOptions>();
    app.add_option("--rig", options->rig, "Rig description (hw/rigs/*.yaml)")->required();
    app.add_option("--duration", options->duration,
                   "How long to record: 10s, 5m, ... (0: until Ctrl-C or SIGTERM)")
        ->capture_default_str();
    app.add_option("--out", options->out, "Folder for session folders")->capture_default_str();
    app.add_option("--compression", options->compression, "Chunk compression: zstd, lz4 or none")
        ->capture_default_str();
    app.footer(
        "The session goes to <out>/<YYYYmmdd-HHMMSS>-<rig>/ with rig.yaml, log_000.mcap and "
        "session.json; the path of the log is printed on stdout when it is closed.");
    return [options] { return record(*options); };
}

}  // namespace livgm::apps
