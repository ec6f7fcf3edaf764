// SPDX-License-Identifier: MIT
#include "rig_metadata.hpp"

#include <sstream>

#include "livgm/version.hpp"

namespace livgm::apps {
namespace {

template <typename Numbers>
std::string joined(const Numbers& numbers) {
    std::ostringstream out;
    out.precision(10);
    bool first = true;
    for (double v : numbers) out << (first ? "" : " ") << v, first = false;
    return out.str();
}

std::string extrinsicText(const core::Extrinsic& e) {
    return joined(e.translation) + " " + joined(e.rotationRpyDeg);
}

}  // namespace

std::vector<recorder::MetadataRecord> rigMetadata(const core::RigDescription& rig,
                                                  const std::string& rigYamlText) {
    recorder::MetadataRecord description{
        "rig", {{"name", rig.name}, {"file", rig.sourceFile}, {"yaml", rigYamlText}}};

    // Extrinsics are body <- sensor: x y z (m) roll pitch yaw (deg, R = Rz*Ry*Rx).
    recorder::MetadataRecord calibration{"calibration", {}};
    auto& c = calibration.metadata;
    c["extrinsic_convention"] = "body<-sensor: x y z [m] roll pitch yaw [deg], R = Rz*Ry*Rx";
    for (const auto& l : rig.lidars) {
        const std::string k = "lidar." + l.name + ".";
        c[k + "frame_id"] = l.frameId;
        c[k + "extrinsic"] = extrinsicText(l.extrinsic);
        c[k + "time_offset_ns"] = std::to_string(l.timeOffset.count());
    }
    for (const auto& i : rig.imus) {
        const std::string k = "imu." + i.name + ".";
        c[k + "frame_id"] = i.frameId;
        c[k + "extrinsic"] = extrinsicText(i.extrinsic);
        c[k + "time_offset_ns"] = std::to_string(i.timeOffset.count());
        c[k + "noise_gyro_accel_gyrowalk_accelwalk"] =
            joined(std::vector<double>{i.gyroNoise, i.accelNoise, i.gyroBiasWalk, i.accelBiasWalk});
    }
    for (const auto& cam : rig.cameras) {
        const std::string k = "camera." + cam.name + ".";
        c[k + "frame_id"] = cam.frameId;
        c[k + "resolution"] = std::to_string(cam.width) + "x" + std::to_string(cam.height);
        c[k + "intrinsics_fx_fy_cx_cy"] = joined(cam.intrinsics);
        c[k + "distortion_plumb_bob"] = joined(cam.distortion);
        c[k + "extrinsic"] = extrinsicText(cam.extrinsic);
        c[k + "shutter"] = cam.shutter;
        c[k + "line_time_us"] = joined(std::vector<double>{cam.lineTimeUs});
        c[k + "time_offset_ns"] = std::to_string(cam.timeOffset.count());
    }

    recorder::MetadataRecord software{"software", {{"name", "livgm"}, {"version", LIVGM_VERSION}}};
    return {description, calibration, software};
}

}  // namespace livgm::apps
