// SPDX-License-Identifier: MIT
// The camera_info of a rig file's camera (pinhole + plumb_bob), as every camera driver, real or
// simulated, publishes it beside each frame.
#pragma once

#include "livgm/core/messages.hpp"
#include "livgm/core/rig_description.hpp"

namespace livgm::drivers {

core::CameraInfo cameraInfoOf(const core::CameraDescription& camera);

// Half a rolling shutter's readout (rows x line time / 2): how far the middle row, whose time a
// frame's stamp is, lies from the first row's. Zero for a global shutter.
core::Duration halfReadout(const core::CameraDescription& camera);

}  // namespace livgm::drivers
