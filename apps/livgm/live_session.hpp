// SPDX-License-Identifier: MIT
// A live session: devices publish onto the bus, the recorder writes the session folder, the
// live LIO maps along, until the duration ends, a signal arrives, the disk gives out or the
// source runs dry. `livgm record` runs it on a rig's devices, `livgm replay` on a recorded log.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "livgm/core/rig_description.hpp"
#include "livgm/drivers/device.hpp"
#include "livgm/recorder/recorder.hpp"
#include "livgm/sim/world.hpp"
#include "livgm/sync/sync_service.hpp"

namespace livgm::apps {

// The command-line options both commands share, as typed.
struct LiveSessionOptions {
    std::string duration = "0";
    std::string out = "out";
    std::string compression = "zstd";
    std::string fsync = "chunk";
    std::string splitSize = "2GB";
    std::string splitDuration = "0";
    std::string minFree = "256MB";
    std::string queueMemory = "512MB";
    std::string statusEvery = "10s";
    size_t queueCapacity = 16384;
    bool lio = false;
    bool map = false;  // train the Gaussian map along (needs lio)
    double mapBudget = 0.5;
    int mapIterations = 3000;
    int mapDownscale = 2;
    size_t mapMaxFrames = 600;
};

void addLiveSessionOptions(CLI::App& app, LiveSessionOptions& options,
                           const std::string& durationHelp);

// What a session needs, checked before anything touches the disk.
struct LiveSession {
    std::string command;  // "livgm record": how errors begin
    core::RigDescription rig;
    std::string rigFile;
    std::string rigYaml;
    core::Duration duration{};
    recorder::RecorderOptions recorder;
    uint64_t queueBytes = 0;
    core::Duration statusEvery{};
    // The device clocks, and the rig file's `sync:` lines when it has them; started before the
    // devices and stopped after them. Null in a replay (the log's stamps are kept).
    std::unique_ptr<sync::SyncService> sync;
    std::vector<std::unique_ptr<drivers::Device>> devices;
    std::shared_ptr<const sim::World> world;  // a simulated rig's world: writes gt/
    std::function<bool()> sourceFinished;     // a replay: the log has been played out
    std::string groundTruthFrom;              // a replay: the replayed session's gt/, copied
};

// Loads the rig file and checks the options into `session`; returns the error to print, or
// empty when every input is good.
std::string loadLiveSession(const LiveSessionOptions& options, const std::string& rigFile,
                            LiveSession& session);

// Runs it; returns the exit code.
int runLiveSession(const LiveSessionOptions& options, LiveSession& session);

}  // namespace livgm::apps
