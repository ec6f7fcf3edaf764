// SPDX-License-Identifier: MIT
#include "live_session.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "live_lio.hpp"
#include "live_map.hpp"
#include "livgm/core/unit_text.hpp"
#include "livgm/recorder/service_notifier.hpp"
#include "livgm/recorder/session.hpp"
#include "livgm/sim/ground_truth.hpp"
#include "livgm/version.hpp"
#include "record_status.hpp"
#include "rig_metadata.hpp"
#include "walk_start.hpp"

namespace livgm::apps {
namespace {

volatile std::sig_atomic_t gStopSignal = 0;
void onStopSignal(int signal) { gStopSignal = signal; }

std::string startDevices(LiveSession& in, core::Bus& bus) {
    for (auto& device : in.devices) {
        core::Status s = device->configure(bus);
        if (s.isOk()) s = device->start();
        if (!s.isOk()) {
            spdlog::error("{}: {}", device->name(), s.message());
            return "error: " + device->name() + ": " + s.message();
        }
    }
    return "";
}

// Waits for the end of the recording, keeping the status line and systemd informed; returns
// why it ended.
std::string superviseRecording(const LiveSession& in, const core::Bus& bus,
                               const recorder::Recorder& rec, recorder::ServiceNotifier& notifier) {
    RecordStatus status(isatty(STDERR_FILENO) == 1, in.statusEvery);
    // A writer that has not come round its loop for this long is stuck (a hung disk): systemd
    // stops hearing from us and restarts the service.
    const core::Duration stallLimit = notifier.watchdogTimeout().count() > 0
                                          ? notifier.watchdogTimeout() / 2
                                          : core::Duration(std::chrono::seconds(5));
    notifier.ready(status.update(rec.counters(), bus.subscriberCounters()));
    WalkStart walk(in.world, streamTopics(in.rig), in.rig.world.stillSeconds);
    const auto deadline = std::chrono::steady_clock::now() + in.duration;
    auto nextStatus = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    bool stallReported = false;
    std::string reason;
    while (reason.empty()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        const auto now = std::chrono::steady_clock::now();
        if (gStopSignal) reason = "signal " + std::to_string(gStopSignal);
        if (in.duration.count() > 0 && now >= deadline) reason = "duration reached";
        if (in.sourceFinished && in.sourceFinished()) reason = "replay finished";
        if (const std::string why = rec.stopReason(); !why.empty()) {
            reason = "error: recorder: " + why;
        }
        const bool stalled = rec.stalledFor() > stallLimit;
        if (stalled && !stallReported) {
            spdlog::error(
                "recorder: the writer has made no progress for {:.1f} s: the disk "
                "may be hung (check the cable and dmesg)",
                std::chrono::duration<double>(rec.stalledFor()).count());
        }
        stallReported = stalled;
        notifier.tick(!stalled);
        if (!walk.started()) walk.update(rec.counters().topics);
        if (now >= nextStatus) {
            nextStatus += std::chrono::seconds(1);
            notifier.status(status.update(rec.counters(), bus.subscriberCounters()));
            status.show();
        }
    }
    status.finish();
    return reason;
}

}  // namespace

void addLiveSessionOptions(CLI::App& app, LiveSessionOptions& options,
                           const std::string& durationHelp) {
    app.add_option("--duration", options.duration, durationHelp)
        ->capture_default_str();
    app.add_option("--out", options.out, "Folder for session folders")->capture_default_str();
    app.add_option("--compression", options.compression, "Chunk compression: zstd, lz4 or none")
        ->capture_default_str();
    app.add_option("--fsync", options.fsync,
                   "When to push data to the disk: chunk (after every chunk: a power cut loses "
                   "at most about 1 s), close, or never")
        ->capture_default_str();
    app.add_option("--split-size", options.splitSize,
                   "Start a new log file past this size: 500MB, 2GB, ... (0: never)")
        ->capture_default_str();
    app.add_option("--split-duration", options.splitDuration,
                   "Start a new log file after this long: 5m, 1h, ... (0: never)")
        ->capture_default_str();
    app.add_option("--min-free", options.minFree,
                   "Stop recording, cleanly, when the disk has less than this left")
        ->capture_default_str();
    app.add_option("--queue-memory", options.queueMemory,
                   "Most memory that messages waiting for the disk may hold; past it they are "
                   "dropped and counted per topic")
        ->capture_default_str();
    app.add_option("--status-every", options.statusEvery,
                   "When stderr is not a terminal, log the status line this often")
        ->capture_default_str();
    app.add_flag("--lio", options.lio,
                 "Run the LiDAR-inertial odometry while recording; writes SESSION/map as "
                 "livgm lio does");
    app.add_flag("--map", options.map,
                 "With --lio: train the Gaussian map while recording, on the camera's frames posed "
                 "by the live LIO; writes SESSION/map/gaussians.ply and train_stats.json as "
                 "livgm train does");
    app.add_option("--map-budget", options.mapBudget,
                   "Seconds of training per second of recorded data, at most (the trainer runs at "
                   "the lowest priority and only falls behind)")
        ->check(CLI::Range(0.01, 10.0))
        ->capture_default_str();
    app.add_option("--map-iterations", options.mapIterations,
                   "Iterations the live map's schedule (learning rates, densification) is laid "
                   "out for; training stops there")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    app.add_option("--map-downscale", options.mapDownscale, "Train on frames this many times smaller")
        ->check(CLI::Range(1, 16))
        ->capture_default_str();
    app.add_option("--map-max-frames", options.mapMaxFrames,
                   "Training frames kept in memory (about 1 MB each at 320 x 256); past it every "
                   "other one is let go")
        ->check(CLI::Range(size_t{8}, size_t{100000}))
        ->capture_default_str();
}

std::string loadLiveSession(const LiveSessionOptions& options, const std::string& rigFile,
                            LiveSession& in) {
    auto rig = core::loadRigDescription(rigFile);
    if (!rig.isOk()) return rig.status().message();
    in.rig = std::move(rig).value();
    std::ostringstream yaml;
    yaml << std::ifstream(rigFile).rdbuf();
    in.rigYaml = yaml.str();
    in.rigFile = rigFile;
    const auto duration = [](const std::string& flag, const std::string& text, auto& out) {
        auto d = core::parseDuration(text);
        if (!d.isOk()) return flag + ": " + d.status().message();
        out = d.value();
        return std::string();
    };
    const auto size = [](const std::string& flag, const std::string& text, uint64_t& out) {
        auto b = core::parseByteSize(text);
        if (!b.isOk()) return flag + ": " + b.status().message();
        out = b.value();
        return std::string();
    };
    auto& r = in.recorder;
    for (const std::string& error :
         {duration("--duration", options.duration, in.duration),
          duration("--split-duration", options.splitDuration, r.maxFileDuration),
          duration("--status-every", options.statusEvery, in.statusEvery),
          size("--split-size", options.splitSize, r.maxFileBytes),
          size("--min-free", options.minFree, r.minFreeBytes),
          size("--queue-memory", options.queueMemory, in.queueBytes)}) {
        if (!error.empty()) return error;
    }
    if (!recorder::compressionFromName(options.compression, r.mcap.compression)) {
        return "--compression: '" + options.compression + "' is not one of zstd, lz4, none";
    }
    if (!recorder::syncPolicyFromName(options.fsync, r.mcap.sync)) {
        return "--fsync: '" + options.fsync + "' is not one of chunk, close, never";
    }
    if (r.maxFileBytes != 0 && r.maxFileBytes < 2 * r.mcap.chunkSize) {
        return "--split-size: " + options.splitSize + " is smaller than two chunks (" +
               std::to_string(2 * r.mcap.chunkSize / 1'000'000) + " MB); use 0 for no split";
    }
    if (options.map) {
        if (!options.lio) return "--map trains on the live LIO's poses and points: add --lio";
        if (in.rig.lidars.empty()) return "--map needs the LIO, and " + rigFile + " has no LiDAR";
        if (const std::string why = liveMapUnusable(in.rig); !why.empty()) return "--map: " + why;
    }
    r.mcap.library = "livgm " LIVGM_VERSION;
    r.metadata = rigMetadata(in.rig, in.rigYaml);
    return "";
}

int runLiveSession(const LiveSessionOptions& options, LiveSession& in) {
    const core::Stamp start = core::rigNow();
    auto dir = recorder::createSessionDir(options.out, in.rig.name, in.rigFile, start);
    if (!dir.isOk()) {
        std::cerr << in.command << ": " << dir.status().message() << "\n";
        return 1;
    }
    core::Bus bus;
    in.recorder.directory = dir.value();
    in.recorder.queueDrops = [&bus] {
        for (const auto& s : bus.subscriberCounters()) {
            if (s.name == "recorder") return s.droppedByTopic;
        }
        return std::map<std::string, uint64_t>{};
    };
    auto recorder = recorder::Recorder::open(
        in.recorder, bus.subscribe("recorder", options.queueCapacity, in.queueBytes));
    if (!recorder.isOk()) {
        std::cerr << in.command << ": " << recorder.status().message() << "\n";
        return 1;
    }
    recorder.value()->start();
    std::unique_ptr<LiveLio> liveLio;
    if (options.lio && !in.rig.lidars.empty()) liveLio = std::make_unique<LiveLio>(bus, in.rig);
    std::unique_ptr<LiveMap> liveMap;
    if (options.map && liveLio) {
        LiveMapOptions mo;
        mo.budget = options.mapBudget, mo.iterations = options.mapIterations, mo.downscale = options.mapDownscale;
        mo.maxFrames = options.mapMaxFrames;
        liveMap = std::make_unique<LiveMap>(bus, in.rig, *liveLio, mo);
    }
    recorder::ServiceNotifier notifier;
    std::signal(SIGINT, onStopSignal);
    std::signal(SIGTERM, onStopSignal);
    std::string stopReason;
    if (in.sync) {
        if (auto s = in.sync->start(bus); !s.isOk()) {
            spdlog::error("sync: {}", s.message());
            stopReason = "error: sync: " + s.message();
        }
    }
    if (stopReason.empty()) stopReason = startDevices(in, bus);
    if (stopReason.empty()) {
        spdlog::info("recording {} into {}{}", in.rig.name, dir.value(),
                     in.duration.count() > 0 ? "" : " until Ctrl-C");
        stopReason = superviseRecording(in, bus, *recorder.value(), notifier);
    }
    notifier.stopping(stopReason);

    recorder::SessionReport report;
    // Stop in reverse order: a driver says goodbye to its device (stop sampling) before a
    // simulated device it depends on goes away.
    for (auto it = in.devices.rbegin(); it != in.devices.rend(); ++it) (void)(*it)->stop();
    if (in.sync) in.sync->stop();
    for (auto& device : in.devices) {
        report.devices.push_back({device->name(), drivers::toString(device->state()),
                                  device->counters(), device->lastError()});
    }
    bus.close();
    const core::Status written = recorder.value()->finish();
    if (liveLio) {
        // The map is a by-product: its failure is reported, the recording stands.
        if (auto s = liveLio->finish(dir.value()); !s.isOk()) {
            spdlog::error("lio: {}", s.message());
        } else {
            spdlog::info("lio: trajectory and planes in {}/map", dir.value());
        }
    }
    if (liveMap) {
        // As the LIO's: a map that fails leaves the recording as it is.
        if (auto s = liveMap->finish(dir.value()); !s.isOk()) spdlog::error("map: {}", s.message());
    }
    report.softwareVersion = LIVGM_VERSION;
    report.rigName = in.rig.name;
    report.rigFile = in.rigFile;
    report.start = start;
    report.stop = core::rigNow();
    report.stopReason = stopReason;
    report.recorder = recorder.value()->counters();
    report.logFiles = report.recorder.files;
    report.queues = bus.subscriberCounters();
    for (const auto& s : report.queues) report.busDrops += s.dropped;
    report.health = !written.isOk()   ? written.message()
                    : report.busDrops ? "dropped messages"
                                      : "ok";
    if (auto s = recorder::writeSessionJson(dir.value() + "/session.json", report); !s.isOk()) {
        spdlog::error("{}", s.message());
    }
    // Ground truth last, after session.json: on a nearly full disk it must not cost the
    // recording its report.
    if (!in.groundTruthFrom.empty()) {
        // A replay of a simulated session stays checkable against the same ground truth.
        std::error_code ec;
        std::filesystem::copy(in.groundTruthFrom, dir.value() + "/gt",
                              std::filesystem::copy_options::recursive, ec);
        if (ec) spdlog::error("ground truth: cannot copy {}: {}", in.groundTruthFrom, ec.message());
    }
    if (in.world) {
        // A simulated rig's recording is as checkable as a generated session.
        const auto gt =
            sim::writeGroundTruth(*in.world, start, report.stop, 0.01, dir.value() + "/gt");
        if (!gt.isOk()) spdlog::error("ground truth: {}", gt.status().message());
    }
    spdlog::info("{} messages in {} file(s) in {} ({} bytes), {} dropped, {} lost",
                 report.recorder.messagesWritten, report.logFiles.size(), dir.value(),
                 report.recorder.fileBytes, report.busDrops, report.recorder.messagesLost);
    for (const auto& name : report.logFiles) std::cout << dir.value() << "/" << name << "\n";
    if (!written.isOk()) {
        std::cerr << in.command << ": " << written.message() << "\n";
        return 1;
    }
    return stopReason.rfind("error", 0) == 0 ? 1 : 0;
}


}  // namespace livgm::apps
