// SPDX-License-Identifier: MIT
// The trainer's tests' frames: a scene rendered by three cameras at y = -0.3, 0 and 0.3 m on the
// world's y axis, each looking along +x (optical x right = world −y, y down = world −z). The
// outer two are trained on, the middle one held out.
#pragma once

#include <vector>

#include "livgm/core/worker_pool.hpp"
#include "livgm/mapping/gaussians/keyframes.hpp"
#include "livgm/mapping/gaussians/rasterizer.hpp"

namespace livgm::testing {

inline std::vector<mapping::gaussians::Keyframe> framesAlongX(const mapping::gaussians::GaussianCloud& truth,
                                                              const mapping::gaussians::PinholeCamera& camera,
                                                              core::WorkerPool& pool) {
    mapping::gaussians::Rasterizer raster(pool);
    std::vector<mapping::gaussians::Keyframe> frames;
    for (float y : {-0.3f, 0.0f, 0.3f}) {
        mapping::gaussians::Keyframe f;
        f.camera = camera;
        f.pose.rotation << 0, -1, 0, 0, 0, -1, 1, 0, 0;
        f.pose.translation = -f.pose.rotation * Eigen::Vector3f(0, y, 0);
        f.rgb = raster.forward(truth, f.camera, f.pose, {}).colour;
        frames.push_back(f);
    }
    return frames;
}

}  // namespace livgm::testing
