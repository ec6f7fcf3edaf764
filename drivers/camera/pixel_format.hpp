// SPDX-License-Identifier: MIT
// The pixel formats the rig's camera delivers, between the names GenICam gives them (SFNC's
// PixelFormat entries) and the encodings of sensor_msgs/Image that the log carries.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace livgm::drivers::camera {

struct PixelFormat {
    std::string genicam;   // "BayerRG8"
    std::string encoding;  // "bayer_rggb8"
    uint32_t bytesPerPixel;
    uint32_t pfnc;  // the GenICam Pixel Format Naming Convention code (Aravis's ArvPixelFormat)
};

// By the rig file's encoding (bayer_rggb8, mono8, rgb8, and the other Bayer orders).
std::optional<PixelFormat> pixelFormatForEncoding(const std::string& encoding);
// By the camera's GenICam name; empty for a format the recorder cannot carry.
std::optional<PixelFormat> pixelFormatForGenicam(const std::string& genicam);

}  // namespace livgm::drivers::camera
