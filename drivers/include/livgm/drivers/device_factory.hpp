// SPDX-License-Identifier: MIT
// Builds the devices a rig description names; callers never include a concrete driver.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "livgm/core/clock_model.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/core/status.hpp"
#include "livgm/drivers/device.hpp"

namespace livgm::sim {
class World;
}

namespace livgm::drivers {

// Live: real drivers and simulated devices on the rig clock. Offline: every device simulated,
// for generating a session faster than real time (a livox LiDAR with a simulator becomes its
// scan model directly, without the protocol in between; a real device is an error).
enum class DeviceMode { Live, Offline };

// `worldOrigin`: the rig time at which the simulated world's trajectory starts; without it the
// rig stands at the walk's first pose until the caller, given the world in `world`, calls
// World::beginWalkAt() (a live recording does once every device streams).
// `clocks`: where the real drivers get the models of their device clocks and the camera its
// trigger matcher (the sync service); a live rig with a Livox or Aravis device needs it.
core::Result<std::vector<std::unique_ptr<Device>>> createDevices(
    const core::RigDescription& rig, DeviceMode mode = DeviceMode::Live,
    std::optional<core::Stamp> worldOrigin = {}, std::shared_ptr<const sim::World>* world = nullptr,
    core::ClockProvider* clocks = nullptr);

}  // namespace livgm::drivers
