// SPDX-License-Identifier: MIT
#include "avia_scan_model.hpp"

#include <cmath>

namespace livgm::drivers::sim {

AviaScanModel::AviaScanModel(std::shared_ptr<const World> world, const core::Extrinsic& extrinsic,
                             double maxRangeM, double rangeNoiseM, uint64_t seed)
    : world_(std::move(world)),
      bodyFromSensor_(toIsometry(extrinsic)),
      maxRangeM_(maxRangeM),
      rangeNoiseM_(rangeNoiseM),
      noise_(seed) {}

Eigen::Vector3d AviaScanModel::direction(uint64_t n, int& laser) {
    // A rose curve r = cos(k·φ) with an irrational k never closes, so coverage keeps growing
    // with integration time, as the Avia's does. The six lasers trace it rotated by 60°, and
    // shot n is fired by laser n mod 6 (the vendor's line assignment).
    constexpr double kHalfWidth = 70.4 / 2 * M_PI / 180, kHalfHeight = 77.2 / 2 * M_PI / 180;
    constexpr double kPetals = 1.6180339887;
    constexpr double kShotsPerLaserPerSecond = 240000.0 / 6;
    laser = static_cast<int>(n % 6);
    const double t = static_cast<double>(n / 6) / kShotsPerLaserPerSecond;
    const double phi = 2 * M_PI * 17.0 * t + laser * M_PI / 3;
    const double r = std::cos(kPetals * phi);
    const double azimuth = kHalfWidth * r * std::cos(phi);
    const double elevation = kHalfHeight * r * std::sin(phi);
    return Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                           std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
}

std::optional<Shot> measureBeam(const World& world, const Eigen::Isometry3d& bodyFromSensor,
                                const Eigen::Vector3d& dirSensor, core::Stamp t, double maxRangeM,
                                double rangeNoiseM, GaussianNoise& noise) {
    // Each shot sees the world from where the rig is at that shot's own time.
    const RigPose pose = world.poseAt(t);
    const Eigen::Vector3d from = pose.position + pose.orientation * bodyFromSensor.translation();
    const Eigen::Vector3d dirWorld = pose.orientation * bodyFromSensor.linear() * dirSensor;
    // The beam goes through transparent glass and comes back oddly from noisy glass.
    const auto hit = world.lidarReturn(from, dirWorld, maxRangeM, noise.uniform());
    if (!hit) return std::nullopt;
    return Shot{dirSensor * (hit->range + noise(rangeNoiseM)), hit->reflectivity, 0};
}

std::optional<Shot> AviaScanModel::measure(uint64_t n, core::Stamp t) {
    int laser = 0;
    const Eigen::Vector3d dir = direction(n, laser);
    auto shot = measureBeam(*world_, bodyFromSensor_, dir, t, maxRangeM_, rangeNoiseM_, noise_);
    if (shot) shot->laser = laser;
    return shot;
}

SpinningScanModel::SpinningScanModel(std::shared_ptr<const World> world,
                                     const core::Extrinsic& extrinsic, double maxRangeM,
                                     double rangeNoiseM, uint64_t seed)
    : world_(std::move(world)),
      bodyFromSensor_(toIsometry(extrinsic)),
      maxRangeM_(maxRangeM),
      rangeNoiseM_(rangeNoiseM),
      noise_(seed) {}

Eigen::Vector3d SpinningScanModel::direction(uint64_t n, int& beam) {
    beam = static_cast<int>(n % kBeams);
    const auto column = static_cast<double>((n / kBeams) % kColumns);
    const double azimuth = 2 * M_PI * column / kColumns;
    const double elevation = (22.5 - 45.0 * beam / (kBeams - 1)) * M_PI / 180;
    return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
            std::sin(elevation)};
}

std::optional<Shot> SpinningScanModel::measure(uint64_t n, core::Stamp t) {
    int beam = 0;
    const Eigen::Vector3d dir = direction(n, beam);
    auto shot = measureBeam(*world_, bodyFromSensor_, dir, t, maxRangeM_, rangeNoiseM_, noise_);
    if (shot) shot->laser = beam;
    return shot;
}

}  // namespace livgm::drivers::sim
