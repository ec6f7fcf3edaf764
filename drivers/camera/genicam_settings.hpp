// SPDX-License-Identifier: MIT
// Brings a GenICam camera to the rig file's settings through Aravis, in the order the features
// depend on each other (binning before the region, the region before the rate, the trigger
// last: Aravis's frame-rate call clears the triggers). Every value set is read back; a value the
// camera refuses is an error that names the feature, the value and what the camera allows.
#pragma once

#include <arv.h>

#include <string>
#include <vector>

#include "livgm/core/rig_description.hpp"
#include "livgm/core/status.hpp"
#include "pixel_format.hpp"

namespace livgm::drivers::camera {

struct AppliedSettings {
    std::vector<std::string> readBack;  // "PixelFormat = BayerRG8", one per feature, for the log
    PixelFormat format;
    uint32_t width = 0, height = 0;
    uint32_t payloadBytes = 0;
};

core::Result<AppliedSettings> applySettings(ArvCamera* camera,
                                            const core::CameraDescription& description);

// The message of an Aravis error, and clears it.
std::string takeError(GError*& error);

}  // namespace livgm::drivers::camera
