// SPDX-License-Identifier: MIT
#include "avia_scan_model.hpp"

#include <cmath>

namespace livgm::drivers::sim {

Eigen::Vector3d aviaRosette(uint64_t n, int& laser) {
    constexpr double kHalfWidth = 70.4 / 2 * M_PI / 180, kHalfHeight = 77.2 / 2 * M_PI / 180;
    constexpr double kPetals = 1.6180339887;
    constexpr double kShotsPerLaserPerSecond = 240000.0 / 6;
    laser = static_cast<int>(n % 6);
    const double t = static_cast<double>(n / 6) / kShotsPerLaserPerSecond;
    const double phi = 2 * M_PI * 17.0 * t + laser * M_PI / 3;
    const double r = std::cos(kPetals * phi);
    const double azimuth = kHalfWidth * r * std::cos(phi);
    const double elevation = kHalfHeight * r * std::sin(phi);
    return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
            std::sin(elevation)};
}

Eigen::Vector3d spinning128(uint64_t n, int& beam) {
    beam = static_cast<int>(n % kSpinningBeams);
    const auto column = static_cast<double>((n / kSpinningBeams) % kSpinningColumns);
    const double azimuth = 2 * M_PI * column / kSpinningColumns;
    const double elevation = (22.5 - 45.0 * beam / (kSpinningBeams - 1)) * M_PI / 180;
    return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
            std::sin(elevation)};
}

ScanModel::ScanModel(ScanPattern pattern, std::shared_ptr<const World> world,
                     const core::Extrinsic& extrinsic, double maxRangeM, double rangeNoiseM,
                     uint64_t seed)
    : pattern_(pattern),
      world_(std::move(world)),
      bodyFromSensor_(toIsometry(extrinsic)),
      maxRangeM_(maxRangeM),
      rangeNoiseM_(rangeNoiseM),
      noise_(seed) {}

std::optional<Shot> ScanModel::measure(uint64_t n, core::Stamp t) {
    // Each shot sees the world from where the rig is at that shot's own time.
    int line = 0;
    const Eigen::Vector3d dirSensor = pattern_(n, line);
    const RigPose pose = world_->poseAt(t);
    const Eigen::Vector3d from = pose.position + pose.orientation * bodyFromSensor_.translation();
    const Eigen::Vector3d dirWorld = pose.orientation * bodyFromSensor_.linear() * dirSensor;
    // The beam goes through transparent glass and comes back oddly from noisy glass.
    const auto hit = world_->lidarReturn(from, dirWorld, maxRangeM_, noise_.uniform());
    if (!hit) return std::nullopt;
    return Shot{dirSensor * (hit->range + noise_(rangeNoiseM_)), hit->reflectivity, line};
}

}  // namespace livgm::drivers::sim
