// SPDX-License-Identifier: MIT
// The camera_info of a rig file's camera (pinhole + plumb_bob), as every camera driver, real or
// simulated, publishes it beside each frame.
#pragma once

#include "livgm/core/messages.hpp"
#include "livgm/core/rig_description.hpp"

namespace livgm::drivers {

core::CameraInfo cameraInfoOf(const core::CameraDescription& camera);

}  // namespace livgm::drivers
