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

int record(const RecordOptions& options) {
    auto rig = core::loadRigDescription(options.rig);
    if (!rig.isOk()) {
        std::cerr << "livgm record: " << rig.status().message() << "\n";
        return 2;
    }
    auto duration = core::parseDuration(options.duration);
    if (!duration.isOk()) {
        std::cerr << "livgm record: --duration: " << duration.status().message() << "\n";
        return 2;
    }
    recorder::Compression compression;
    if (!recorder::compressionFromName(options.compression, compression)) {
        std::cerr << "livgm record: --compression: '" << options.compression
                  << "' is not one of zstd, lz4, none\n";
        return 2;
    }
    auto devices = drivers::createDevices(rig.value());
    if (!devices.isOk()) {
        std::cerr << "livgm record: " << devices.status().message() << "\n";
        return 2;
    }

    const core::Stamp start = core::rigNow();
    auto dir = recorder::createSessionDir(options.out, rig->name, options.rig, start);
    if (!dir.isOk()) {
        std::cerr << "livgm record: " << dir.status().message() << "\n";
        return 1;
    }
    core::Bus bus;
    recorder::RecorderOptions recorderOptions;
    recorderOptions.path = dir.value() + "/" + recorder::logFileName(0);
    recorderOptions.mcap.compression = compression;
    recorderOptions.mcap.library = "livgm " LIVGM_VERSION;
    auto recorder = recorder::Recorder::open(recorderOptions, bus.subscribe("recorder", options.queueCapacity));
    if (!recorder.isOk()) {
        std::cerr << "livgm record: " << recorder.status().message() << "\n";
        return 1;
    }
    recorder.value()->start();

    std::signal(SIGINT, onStopSignal);
    std::signal(SIGTERM, onStopSignal);
    std::string stopReason = "duration reached";
    for (auto& device : devices.value()) {
        core::Status s = device->configure(bus);
        if (s.isOk()) s = device->start();
        if (!s.isOk()) {
            spdlog::error("{}: {}", device->name(), s.message());
            stopReason = "error: " + s.message();
            break;
        }
    }
    spdlog::info("recording {} into {}{}", rig->name, dir.value(),
                 duration->count() > 0 ? "" : " until Ctrl-C");
    const auto deadline = std::chrono::steady_clock::now() + duration.value();
    while (stopReason == "duration reached" && !gStopSignal &&
           (duration->count() == 0 || std::chrono::steady_clock::now() < deadline)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (gStopSignal) stopReason = "signal " + std::to_string(gStopSignal);

    recorder::SessionReport report;
    for (auto& device : devices.value()) {
        (void)device->stop();
        report.devices.push_back({device->name(), drivers::toString(device->state()), device->counters(),
                                  device->lastError()});
    }
    bus.close();
    const core::Status written = recorder.value()->finish();
    report.softwareVersion = LIVGM_VERSION;
    report.rigName = rig->name;
    report.rigFile = options.rig;
    report.start = start;
    report.stop = core::rigNow();
    report.stopReason = stopReason;
    report.logFiles = {recorder::logFileName(0)};
    report.recorder = recorder.value()->counters();
    for (const auto& s : bus.subscriberCounters()) report.busDrops += s.dropped;
    report.health = written.isOk() ? (report.busDrops ? "dropped messages" : "ok") : written.message();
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
    app.footer("The session goes to <out>/<YYYYmmdd-HHMMSS>-<rig>/ with rig.yaml, log_000.mcap and "
               "session.json; the path of the log is printed on stdout when it is closed.");
    return [options] { return record(*options); };
}

}  // namespace livgm::apps
