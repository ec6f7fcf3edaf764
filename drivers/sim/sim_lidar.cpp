// SPDX-License-Identifier: MIT
#include "sim_lidar.hpp"

#include <cmath>

namespace livgm::drivers::sim {

SimLidar::SimLidar(const core::LidarDescription& description,
                   std::shared_ptr<const AnalyticWorld> world)
    : PeriodicDevice(description.name, description.scanPeriod, world->origin()),
      description_(description),
      world_(std::move(world)),
      bodyFromSensor_(toIsometry(description.extrinsic)),
      noise_(world_->seed() * 7919 + 1) {}

Eigen::Vector3d SimLidar::patternDirection(uint64_t n, double pointsPerSecond, int& laser) {
    // A rose curve r = cos(k·φ) with an irrational k never closes, so coverage keeps growing
    // with integration time, as the Avia's does. The six lasers trace it rotated by 60°.
    constexpr double kHalfWidth = 70.4 / 2 * M_PI / 180, kHalfHeight = 77.2 / 2 * M_PI / 180;
    constexpr double kPetals = 1.6180339887;
    laser = static_cast<int>(n % 6);
    const double t = static_cast<double>(n / 6) / (pointsPerSecond / 6);
    const double phi = 2 * M_PI * 17.0 * t + laser * M_PI / 3;
    const double r = std::cos(kPetals * phi);
    const double azimuth = kHalfWidth * r * std::cos(phi);
    const double elevation = kHalfHeight * r * std::sin(phi);
    return Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                           std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
}

void SimLidar::produce(core::Stamp stamp) {
    auto cloud = std::make_shared<core::PointCloud>();
    cloud->header.stamp = stamp;
    cloud->header.frameId = description_.frameId;
    const double spacingNs = 1e9 / description_.pointsPerSecond;
    const auto count = static_cast<uint64_t>(
        std::llround(core::toSeconds(description_.scanPeriod) * description_.pointsPerSecond));
    cloud->points.reserve(count);
    for (uint64_t i = 0; i < count; ++i, ++pointIndex_) {
        const auto offset = static_cast<uint32_t>(std::llround(static_cast<double>(i) * spacingNs));
        // Each point sees the world from where the rig is at that point's own time.
        const RigPose pose = world_->poseAt(stamp + core::Duration(offset));
        int laser = 0;
        const Eigen::Vector3d dirSensor =
            patternDirection(pointIndex_, description_.pointsPerSecond, laser);
        const Eigen::Vector3d from =
            pose.position + pose.orientation * bodyFromSensor_.translation();
        const Eigen::Vector3d dirWorld = pose.orientation * bodyFromSensor_.linear() * dirSensor;
        const auto hit = world_->raycast(from, dirWorld, description_.maxRangeM);
        if (!hit) continue;  // no return: the Avia reports nothing either
        const Eigen::Vector3d p = dirSensor * (hit->range + noise_(description_.rangeNoiseM));
        core::LidarPoint point;
        point.x = static_cast<float>(p.x());
        point.y = static_cast<float>(p.y());
        point.z = static_cast<float>(p.z());
        point.intensity = static_cast<float>(std::round(255 * hit->reflectivity));
        point.line = static_cast<uint8_t>(laser);
        point.offsetNs = offset;
        cloud->points.push_back(point);
    }
    cloud->header.receiveTime = core::rigNow();
    {
        std::lock_guard lock(countersMutex_);
        ++scans_;
        points_ += cloud->points.size();
    }
    bus().publish({description_.topicPrefix + "/lidar", std::move(cloud)});
}

std::map<std::string, uint64_t> SimLidar::counters() const {
    std::lock_guard lock(countersMutex_);
    return {{"scans", scans_}, {"points", points_}};
}

}  // namespace livgm::drivers::sim
