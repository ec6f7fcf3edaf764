// SPDX-License-Identifier: MIT
// The simulated MV-CA013 as apps see it: a Device that serves the synthetic world's images over
// GigE Vision (drivers/sim/sim_gige_camera.hpp) on the camera's aravis.simulator address.
#pragma once

#include <memory>

#include "livgm/core/rig_description.hpp"
#include "livgm/drivers/device.hpp"

namespace livgm::drivers {

core::Result<std::unique_ptr<Device>> createSimulatedGigeCamera(const core::CameraDescription& camera,
                                                               const core::WorldDescription& world,
                                                               core::Stamp worldOrigin);

}  // namespace livgm::drivers
