// SPDX-License-Identifier: MIT
// What `livgm lio` and `livgm record --lio` leave in SESSION/map: trajectory.tum,
// voxel_planes.ply and lio_stats.json, and the LIO's settings for a rig.
#pragma once

#include <string>
#include <vector>

#include "livgm/core/rig_description.hpp"
#include "livgm/mapping/lio/lidar_inertial_odometry.hpp"

namespace livgm::apps {

// Resident memory, sampled every 100 scans: the peak alone cannot show that memory stays flat.
struct MemorySample {
    size_t scans;
    double sessionSeconds;
    double residentMb;
    size_t mapRoots;
};
double residentMegabytes();

// The LIO for the rig's first LiDAR and its built-in IMU.
mapping::LioConfig lioConfigFor(const core::RigDescription& rig);

// Writes the three files into `dir` and logs what the LIO skipped.
core::Status writeLioOutputs(const std::string& dir, const mapping::LidarInertialOdometry& lio,
                             const std::vector<MemorySample>& memory);

}  // namespace livgm::apps
