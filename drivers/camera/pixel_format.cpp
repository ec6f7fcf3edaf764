// SPDX-License-Identifier: MIT
#include "pixel_format.hpp"

#include <arv.h>

#include <array>

namespace livgm::drivers::camera {
namespace {

// GenICam names the Bayer pattern by its first two pixels of the first row, as ROS does.
const std::array<PixelFormat, 6> kFormats{{
    {"BayerRG8", "bayer_rggb8", 1, ARV_PIXEL_FORMAT_BAYER_RG_8},
    {"BayerBG8", "bayer_bggr8", 1, ARV_PIXEL_FORMAT_BAYER_BG_8},
    {"BayerGB8", "bayer_gbrg8", 1, ARV_PIXEL_FORMAT_BAYER_GB_8},
    {"BayerGR8", "bayer_grbg8", 1, ARV_PIXEL_FORMAT_BAYER_GR_8},
    {"Mono8", "mono8", 1, ARV_PIXEL_FORMAT_MONO_8},
    {"RGB8", "rgb8", 3, ARV_PIXEL_FORMAT_RGB_8_PACKED},
}};

}  // namespace

std::optional<PixelFormat> pixelFormatForEncoding(const std::string& encoding) {
    for (const auto& f : kFormats) {
        if (f.encoding == encoding) return f;
    }
    return std::nullopt;
}

std::optional<PixelFormat> pixelFormatForGenicam(const std::string& genicam) {
    for (const auto& f : kFormats) {
        if (f.genicam == genicam) return f;
    }
    return std::nullopt;
}

}  // namespace livgm::drivers::camera
