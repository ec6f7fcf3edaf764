// SPDX-License-Identifier: MIT
#include "pixel_format.hpp"

#include <array>

namespace livgm::drivers::camera {
namespace {

// GenICam names the Bayer pattern by its first two pixels of the first row, as ROS does.
const std::array<PixelFormat, 6> kFormats{{
    {"BayerRG8", "bayer_rggb8", 1},
    {"BayerBG8", "bayer_bggr8", 1},
    {"BayerGB8", "bayer_gbrg8", 1},
    {"BayerGR8", "bayer_grbg8", 1},
    {"Mono8", "mono8", 1},
    {"RGB8", "rgb8", 3},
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
