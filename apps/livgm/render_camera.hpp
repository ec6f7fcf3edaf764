// SPDX-License-Identifier: MIT
// The camera of `livgm render`, from a small YAML file:
//   width: 640                      # pixels
//   height: 512
//   intrinsics: [400, 400, 320, 256]  # fx fy cx cy, pixels
//   poses: camera                   # what the TUM poses are: camera (x forward, y left, z up,
//                                   #   as the rig files and sim export), optical (x right,
//                                   #   y down, z forward) or body (then `extrinsic` is needed)
//   extrinsic: {translation: [0.05, 0, -0.06], rotation_rpy_deg: [0, 0, 0]}  # body ← camera
//   background: [0, 0, 0]           # RGB in [0, 1] where no Gaussian is (default: the map's own)
//   near_m: 0.2                     # Gaussians closer than this are not drawn
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "livgm/core/status.hpp"
#include "livgm/mapping/gaussians/camera.hpp"
#include "livgm/mapping/gaussians/rasterizer.hpp"

namespace livgm::apps {

struct RenderCamera {
    mapping::gaussians::PinholeCamera pinhole;
    mapping::gaussians::RenderSettings settings;
    // A pose of the TUM file (X → world) times this is world ← optical.
    Eigen::Isometry3d poseFromOptical = Eigen::Isometry3d::Identity();
};

core::Result<RenderCamera> loadRenderCamera(const std::string& path);

// The same camera at another size: intrinsics scale with it.
mapping::gaussians::PinholeCamera resized(const mapping::gaussians::PinholeCamera& camera,
                                          int width, int height);

}  // namespace livgm::apps
