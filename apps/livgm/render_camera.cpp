// SPDX-License-Identifier: MIT
#include "render_camera.hpp"

#include "livgm/core/config_map.hpp"
#include "livgm/sim/world.hpp"

namespace livgm::apps {

namespace {

// The camera frame of the rig files (x forward, y left, z up) ← the optical frame.
Eigen::Matrix3d cameraFromOptical() {
    Eigen::Matrix3d r;
    r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    return r;
}

}  // namespace

core::Result<RenderCamera> loadRenderCamera(const std::string& path) {
    try {
        auto map = core::ConfigMap::loadFile(path);
        RenderCamera camera;
        camera.pinhole.width = int(map.requiredInteger("width", 1, 16384));
        camera.pinhole.height = int(map.requiredInteger("height", 1, 16384));
        const auto k = map.requiredNumbers("intrinsics", 4, 0, 1e6);
        if (k[0] <= 0 || k[1] <= 0) map.fail("intrinsics", "fx and fy must be positive");
        camera.pinhole.fx = k[0], camera.pinhole.fy = k[1], camera.pinhole.cx = k[2],
        camera.pinhole.cy = k[3];
        const auto poses = map.optionalChoice("poses", {"camera", "optical", "body"}, "camera");
        if (map.has("background")) {
            const auto background = map.requiredNumbers("background", 3, 0, 1);
            camera.settings.background = {background[0], background[1], background[2]};
        }
        camera.settings.nearPlaneM = map.optionalNumber("near_m", 0.001, 1000, 0.2);
        Eigen::Isometry3d bodyFromCamera = Eigen::Isometry3d::Identity();
        if (map.has("extrinsic")) {
            if (poses != "body")
                map.fail("extrinsic",
                         "is only used with 'poses: body'; remove it or set poses: body");
            bodyFromCamera = sim::toIsometry(core::readExtrinsic(map));
        } else if (poses == "body") {
            map.fail("poses",
                     "'body' needs the camera's 'extrinsic' (body ← camera, as in the rig file)");
        }
        map.finish();
        if (poses != "optical") camera.poseFromOptical.linear() = cameraFromOptical();
        if (poses == "body") camera.poseFromOptical = bodyFromCamera * camera.poseFromOptical;
        return camera;
    } catch (const core::ConfigError& e) {
        return core::Status(core::StatusCode::InvalidInput, e.what());
    }
}

mapping::gaussians::PinholeCamera resized(const mapping::gaussians::PinholeCamera& c, int width,
                                          int height) {
    const double sx = double(width) / c.width, sy = double(height) / c.height;
    return {width, height, c.fx * sx, c.fy * sy, c.cx * sx, c.cy * sy};
}

}  // namespace livgm::apps
