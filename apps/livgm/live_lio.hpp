// SPDX-License-Identifier: MIT
// The LIO while recording (`livgm record --lio`): the same LidarInertialOdometry as `livgm lio`,
// on its own bus subscription and thread, so a mapper that falls behind drops its own messages
// (counted in session.json) and never the recorder's.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "livgm/core/bus.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/mapping/lio/lidar_inertial_odometry.hpp"
#include "livgm/mapping/voxelmap/plane_ply.hpp"

namespace livgm::apps {

class LiveLio {
  public:
    LiveLio(core::Bus& bus, const core::RigDescription& rig);
    ~LiveLio();
    // After the bus is closed: takes what is left, then writes SESSION/map.
    core::Status finish(const std::string& sessionDir);

    // What the live map (`--map`) trains on, taken between two scans: the trajectory so far,
    // and the kept points so far (they only grow), each with the id of its plane now.
    struct Progress {
        mapping::Trajectory trajectory;
        mapping::PlanePoints points;
        // Starts the LIO dropped (LioConfig::abandonStartWithinSeconds): with each, the world,
        // the trajectory and the points begin again.
        uint64_t abandonedStarts = 0;
    };
    Progress progress() const;

  private:
    mutable std::mutex mutex_;  // the LIO between scans
    std::shared_ptr<core::MessageQueue> queue_;
    mapping::LidarInertialOdometry lio_;
    std::thread thread_;
};

}  // namespace livgm::apps
