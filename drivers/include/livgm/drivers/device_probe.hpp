// SPDX-License-Identifier: MIT
// Device probes for `livgm doctor`: before a session, is each device of a rig file there and
// reachable as its driver will need it? Each probe looks without taking the device: it listens
// for the LiDAR's broadcast, lists the cameras, reads the CAN interface's state, checks the
// GPIO chip's and serial port's nodes. Simulated devices are skipped (the recorder starts them).
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "livgm/core/rig_description.hpp"

namespace livgm::drivers {

struct ProbeResult {
    enum class Level { Ok, Warning, Failed, Skipped };
    std::string check;   // "lidar avia", "can imu", ...
    Level level = Level::Ok;
    std::string detail;  // what was found, or what is wrong and what to do
};
const char* toString(ProbeResult::Level level);

// `wait`: how long to listen for broadcasts and cameras.
std::vector<ProbeResult> probeRigDevices(const core::RigDescription& rig, std::chrono::milliseconds wait);

}  // namespace livgm::drivers
