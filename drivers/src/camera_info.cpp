// SPDX-License-Identifier: MIT
#include "livgm/drivers/camera_info.hpp"

namespace livgm::drivers {

core::CameraInfo cameraInfoOf(const core::CameraDescription& camera) {
    core::CameraInfo info;
    info.header.frameId = camera.frameId;
    info.width = camera.width;
    info.height = camera.height;
    info.distortionModel = "plumb_bob";
    info.d = camera.distortion;
    const auto [fx, fy, cx, cy] = camera.intrinsics;
    info.k = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
    info.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    info.p = {fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0};
    return info;
}

core::Duration halfReadout(const core::CameraDescription& camera) {
    if (camera.shutter != "rolling") return core::Duration(0);
    return core::Duration(static_cast<int64_t>(camera.height * camera.lineTimeUs * 500.0));
}

}  // namespace livgm::drivers
