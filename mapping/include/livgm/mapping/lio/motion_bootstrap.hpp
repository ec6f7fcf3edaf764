// SPDX-License-Identifier: MIT
// The start of a rig that is already moving (the LIO joined mid-walk, a replay from the middle
// of a log). An IMU alone cannot tell gravity from the walk's accelerations nor give the
// velocity, so the LiDAR goes first: the first scans are registered to each other (rotation
// from the gyro, translation from the planes), and the poses they give, set against the IMU's
// preintegrated motion between them, are a linear system in each scan's velocity and in
// gravity (the LiDAR-inertial initialisation of LI-Init and of visual-inertial systems).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "livgm/mapping/voxelmap/voxel_map.hpp"

namespace livgm::mapping {

struct ImuSample {
    int64_t stampNs;
    Eigen::Vector3d accel, gyro;  // specific force (m/s^2) and angular rate (rad/s)
};

// A scan point in the IMU frame at its own time, with its covariance there.
struct TimedImuPoint {
    int64_t stampNs;
    Eigen::Vector3d p;
    Eigen::Matrix3d cov;
};

struct BootstrapScan {
    int64_t endNs;                     // the time of its last point: where its pose is
    std::vector<TimedImuPoint> points;  // in time order
};

struct BootstrapConfig {
    VoxelMapConfig map;
    double downsampleM = 0.2;  // one point per cell enters a registration
    int maxIterations = 10;    // of each registration: its prior is looser than the LIO's
    // A second and a half of scans: fewer give too short a walk for gravity and velocity to part.
    size_t minScans = 15;
    // The system's gravity must come out near the accelerometer's: further than this fraction
    // and the registrations (or the IMU) are not to be trusted.
    double gravityTolerance = 0.05;
    size_t minMatchedPoints = 50;  // a registration with fewer is not a pose
    // A registration whose position conditioning (UpdateResult) is under this leaves a
    // direction open: a start with such a scan fails (its motion would be a guess there).
    double minConditioning = 0.02;
};

struct BootstrapPose {
    int64_t stampNs;
    Eigen::Matrix3d rotation;  // IMU -> world
    Eigen::Vector3d position;
    // How well the registration placed it: where the scene leaves a direction open (a
    // corridor's axis), the prior's guess stays and this says so.
    Eigen::Matrix3d positionCov = Eigen::Matrix3d::Zero();
    size_t pointsIn = 0, pointsUsed = 0;
};

struct BootstrapResult {
    bool ok = false;
    std::string why;  // when not ok: what failed, for the log
    // In a world whose z is up (gravity (0, 0, -|g|)) and whose origin is the first scan's
    // pose; one pose per scan, then the last scan's velocity and the gravity the system found.
    std::vector<BootstrapPose> poses;
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Matrix3d velocityCov = Eigen::Matrix3d::Zero();  // of the solution, in the world
    Eigen::Matrix3d gravityCov = Eigen::Matrix3d::Zero();   // of gravity's direction and size
    double gravityFound = 0;  // |g| of the unconstrained solution, m/s^2
    // Every scan's points registered (undistorted with the solved motion), in that world.
    std::vector<std::vector<UncertainPoint>> registered;
};

// `imu` covers every scan (its first sample at or before the first point, its last at or after
// the last scan's end); `gravityNorm` is the size gravity is given (the accelerometer's mean).
BootstrapResult bootstrapFromMotion(const std::vector<ImuSample>& imu,
                                    const std::vector<BootstrapScan>& scans, double gravityNorm,
                                    const BootstrapConfig& config);

}  // namespace livgm::mapping
