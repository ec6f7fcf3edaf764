// SPDX-License-Identifier: MIT
// The camera frames a Gaussian map is trained on: each image of a session's camera, demosaiced
// and downscaled with OpenCV, posed by the LIO's trajectory interpolated at the frame's stamp
// times the camera's extrinsic. The pose is in the LIO's world, the map's frame.
#pragma once

#include <string>
#include <vector>

#include "livgm/core/messages.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/core/status.hpp"
#include "livgm/mapping/eval/tum_trajectory.hpp"
#include "livgm/mapping/gaussians/camera.hpp"

namespace livgm::mapping::gaussians {

struct Keyframe {
    int64_t stampNs = 0;
    PinholeCamera camera;     // at the training size
    CameraPose pose;          // camera_from_world, optical frame (x right, y down, z forward)
    std::vector<float> rgb;   // 3 planes of width × height, linear 0..1
    // The LiDAR's depth (optical z, metres) per pixel, 0 where it has none; empty: the frame
    // trains on colour alone (lidar_depth.hpp).
    std::vector<float> depth;
};

struct KeyframeOptions {
    int downscale = 2;  // 1: full size
    int every = 1;      // keep every n-th frame
};

// An image message as a planar RGB frame at 1/downscale size; the error names the encoding it
// cannot read.
core::Result<std::vector<float>> planarRgb(const core::Image& image, int downscale, int& width,
                                           int& height);

// The rig's camera at 1/downscale: intrinsics scale with the image (pixel centres kept).
PinholeCamera scaledCamera(const core::CameraDescription& camera, int downscale);

// world ← optical of the camera when the body is at `worldFromBody`; `bodyFromCamera` is the
// rig file's extrinsic (camera frame x forward, y left, z up).
Eigen::Isometry3d worldFromOptical(const Eigen::Isometry3d& worldFromBody,
                                   const Eigen::Isometry3d& bodyFromCamera);

// OK when the camera's frames can be trained on as they come: no lens distortion yet.
core::Status trainableCamera(const core::CameraDescription& camera);

// An image message as a keyframe of `camera` at 1/downscale, not posed yet; the error names an
// encoding it cannot read or a size the rig file does not give. `livgm record --map` decodes a
// frame as it arrives and poses it once the live LIO has passed its stamp.
core::Result<Keyframe> unposedKeyframe(const core::Image& image, const core::CameraDescription& camera,
                                       int downscale);

// Poses the frame by the body trajectory at its stamp; false when the stamp is outside the
// trajectory or in a gap of it.
bool poseKeyframe(Keyframe& frame, const Trajectory& worldFromBody, const Eigen::Isometry3d& bodyFromCamera);

struct KeyframeLoad {
    std::vector<Keyframe> frames;
    size_t outsideTrajectory = 0;  // frames before the LIO started or in a gap of it
};

// The camera's frames of a session. Fails when the session has no frame of this camera, when
// the camera has lens distortion (not undistorted yet), or when no frame falls inside the
// trajectory.
core::Result<KeyframeLoad> loadKeyframes(const std::string& sessionDir,
                                         const core::CameraDescription& camera,
                                         const Eigen::Isometry3d& bodyFromCamera,
                                         const Trajectory& worldFromBody,
                                         const KeyframeOptions& options = {});

}  // namespace livgm::mapping::gaussians
