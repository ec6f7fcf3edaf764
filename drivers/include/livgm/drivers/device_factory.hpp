// SPDX-License-Identifier: MIT
// Builds the devices a rig description names; callers never include a concrete driver.
#pragma once

#include <memory>
#include <vector>

#include "livgm/core/rig_description.hpp"
#include "livgm/core/status.hpp"
#include "livgm/drivers/device.hpp"

namespace livgm::drivers {

core::Result<std::vector<std::unique_ptr<Device>>> createDevices(const core::RigDescription& rig);

}  // namespace livgm::drivers
