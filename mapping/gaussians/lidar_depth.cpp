// SPDX-License-Identifier: MIT
#include "livgm/mapping/gaussians/lidar_depth.hpp"

#include <algorithm>
#include <cmath>

#include "livgm/mapping/gaussians/rasterizer.hpp"

namespace livgm::mapping::gaussians {

GaussianCloud opaqueSurfaces(const GaussianCloud& cloud) {
    GaussianCloud opaque = cloud;
    std::fill(opaque.opacityLogit.begin(), opaque.opacityLogit.end(), std::log(0.95f / 0.05f));
    return opaque;
}

double attachLidarDepth(std::vector<Keyframe>& frames, const GaussianCloud& lidarStart,
                        core::WorkerPool& pool) {
    const GaussianCloud opaque = opaqueSurfaces(lidarStart);
    Rasterizer raster(pool);
    size_t covered = 0, pixels = 0;
    for (Keyframe& f : frames) {
        f.depth = raster.forward(opaque, f.camera, f.pose, {}).medianDepth;
        covered +=
            size_t(std::count_if(f.depth.begin(), f.depth.end(), [](float d) { return d > 0; }));
        pixels += f.depth.size();
    }
    return pixels > 0 ? double(covered) / double(pixels) : 0.0;
}

}  // namespace livgm::mapping::gaussians
