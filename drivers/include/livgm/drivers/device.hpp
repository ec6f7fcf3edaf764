// SPDX-License-Identifier: MIT
// Device: the contract every driver implements, real or simulated (after ros2_control's
// hardware lifecycle and libcamera's pipeline handlers; shared/notes/code-anchors.md).
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "livgm/core/bus.hpp"
#include "livgm/core/status.hpp"

namespace livgm::drivers {

// Unconfigured --configure--> Configured --start--> Running --stop--> Configured
// Any state can fall into Error; the daemon decides whether to stop and start it again.
enum class DeviceState { Unconfigured, Configured, Running, Error };

const char* toString(DeviceState state);

class Device {
  public:
    virtual ~Device() = default;

    virtual const std::string& name() const = 0;

    // Allocates and opens what the device needs. `bus` is borrowed until the device is
    // destroyed: the device publishes to it from its own thread(s).
    virtual core::Status configure(core::Bus& bus) = 0;
    virtual core::Status start() = 0;
    // Stops publishing; returns once the device's threads have finished.
    virtual core::Status stop() = 0;

    virtual DeviceState state() const = 0;
    // Monotonic counters for session.json and status topics ("messages", "points", ...).
    virtual std::map<std::string, uint64_t> counters() const = 0;
    virtual std::string lastError() const { return {}; }
};

}  // namespace livgm::drivers
