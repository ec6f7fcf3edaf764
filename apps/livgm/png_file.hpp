// SPDX-License-Identifier: MIT
// Writes 8-bit RGB or grey images as PNG (zlib deflate, no filtering): enough for exports that
// any image viewer and Python reader open.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "livgm/core/status.hpp"

namespace livgm::apps {

core::Status writePng(const std::string& path, uint32_t width, uint32_t height, int channels,
                      const std::vector<uint8_t>& pixels);

// bayer_rggb8 to RGB by 2x2 blocks: each block's R, mean G and B for its four pixels. Half the
// resolution in colour, none lost in layout; good enough to look at and to check poses.
std::vector<uint8_t> rgbFromBayerRggb(uint32_t width, uint32_t height, uint32_t step,
                                      const std::vector<uint8_t>& bayer);

}  // namespace livgm::apps
