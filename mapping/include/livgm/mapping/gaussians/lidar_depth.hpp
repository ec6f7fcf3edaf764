// SPDX-License-Identifier: MIT
// The LiDAR's depth in each camera frame, for a depth term in training: the surfaces of the
// LIO's map (its Gaussians at the start, every one rendered nearly opaque) seen from the frame,
// as the median depth per pixel. The photometric loss alone leaves depth free wherever the
// frames agree with it, which a view off the walk then shows as parallax error; the LiDAR
// measured that depth, so the map may be held to it.
#pragma once

#include <vector>

#include "livgm/core/worker_pool.hpp"
#include "livgm/mapping/gaussians/gaussian_cloud.hpp"
#include "livgm/mapping/gaussians/keyframes.hpp"

namespace livgm::mapping::gaussians {

// The cloud with every opacity at 0.95: what its surfaces hide, for depths only.
GaussianCloud opaqueSurfaces(const GaussianCloud& cloud);

// Sets each frame's `depth` to the median depth of `lidarStart` rendered opaque at the frame's
// pose (0 where no surface is). Returns the share of pixels that got a depth.
double attachLidarDepth(std::vector<Keyframe>& frames, const GaussianCloud& lidarStart,
                        core::WorkerPool& pool);

}  // namespace livgm::mapping::gaussians
