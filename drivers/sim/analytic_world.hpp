// SPDX-License-Identifier: MIT
// AnalyticWorld: the v1 world of the simulated rig. A furnished box room with textured
// surfaces and a rig walking a circle through it, all in closed form, so every simulated
// sensor sees one consistent scene and motion. The synthetic world (sim/) replaces it.
#pragma once

#include <Eigen/Geometry>
#include <optional>

#include "livgm/core/rig_description.hpp"
#include "livgm/core/stamp.hpp"

namespace livgm::drivers::sim {

struct RigPose {
    Eigen::Vector3d position;     // world ← body, metres
    Eigen::Matrix3d orientation;  // world ← body; body: x forward, y left, z up
};

// What an IMU rigidly attached to the body frame measures.
struct BodyMotion {
    Eigen::Vector3d angularVelocity;  // rad/s, body frame
    Eigen::Vector3d specificForce;    // m/s², body frame, gravity included
};

struct SurfaceHit {
    double range = 0;
    Eigen::Vector3d rgb;      // albedo 0..1, with texture detail at the centimetre scale
    double reflectivity = 0;  // 0..1
};

// Thread-safe: const after construction.
class AnalyticWorld {
  public:
    // `origin` is the rig time at which the trajectory starts.
    AnalyticWorld(const core::WorldDescription& description, core::Stamp origin);

    core::Stamp origin() const { return origin_; }
    uint64_t seed() const { return description_.seed; }

    RigPose poseAt(core::Stamp stamp) const;
    BodyMotion motionAt(core::Stamp stamp) const;
    std::optional<SurfaceHit> raycast(const Eigen::Vector3d& from, const Eigen::Vector3d& direction,
                                      double maxRange) const;

  private:
    RigPose poseAtSeconds(double t) const;

    core::WorldDescription description_;
    core::Stamp origin_;
};

// body ← sensor rotation and translation from a rig file's extrinsic.
Eigen::Isometry3d toIsometry(const core::Extrinsic& extrinsic);

}  // namespace livgm::drivers::sim
