// SPDX-License-Identifier: MIT
// A recording session on disk (DESIGN.md §6): <out>/<YYYYmmdd-HHMMSS>-<rig>/ with rig.yaml,
// log_NNN.mcap and session.json.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "livgm/core/bus.hpp"
#include "livgm/core/stamp.hpp"
#include "livgm/core/status.hpp"
#include "livgm/recorder/recorder.hpp"

namespace livgm::recorder {

// Creates the session folder (never reusing an existing one) and copies the rig file into it.
core::Result<std::string> createSessionDir(const std::string& outDir, const std::string& rigName,
                                           const std::string& rigFile, core::Stamp start);

std::string logFileName(int index);

// What session.json records. Device counters arrive as plain name/value pairs so the
// recorder never needs a driver header.
struct DeviceReport {
    std::string name;
    std::string state;
    std::map<std::string, uint64_t> counters;
    std::string lastError;
};

struct SessionReport {
    std::string softwareVersion;
    std::string rigName;
    std::string rigFile;
    core::Stamp start;
    core::Stamp stop;
    std::string stopReason;  // "duration reached", "signal", "error: ..."
    std::vector<std::string> logFiles;
    RecorderCounters recorder;
    uint64_t busDrops = 0;                         // messages a full queue refused
    std::vector<core::SubscriberCounters> queues;  // per consumer: drops by topic, memory
    std::vector<DeviceReport> devices;
    std::string health;  // "ok", or what went wrong
};

core::Status writeSessionJson(const std::string& path, const SessionReport& report);

}  // namespace livgm::recorder
