// SPDX-License-Identifier: MIT
// SimLidar: an Avia-like LiDAR in the analytic world: 6 lasers tracing a non-repetitive
// rosette over 70.4° × 77.2°, each point measured at its own time while the rig moves.
#pragma once

#include <memory>
#include <mutex>

#include "analytic_world.hpp"
#include "gaussian_noise.hpp"
#include "livgm/drivers/periodic_device.hpp"

namespace livgm::drivers::sim {

class SimLidar final : public PeriodicDevice {
  public:
    SimLidar(const core::LidarDescription& description, std::shared_ptr<const AnalyticWorld> world);

    std::map<std::string, uint64_t> counters() const override;

    // Unit direction of the n-th point of the pattern in the sensor frame (x forward).
    static Eigen::Vector3d patternDirection(uint64_t n, double pointsPerSecond, int& laser);

  private:
    void produce(core::Stamp stamp) override;
    core::Duration completionDelay() const override { return description_.scanPeriod; }

    core::LidarDescription description_;
    std::shared_ptr<const AnalyticWorld> world_;
    Eigen::Isometry3d bodyFromSensor_;
    GaussianNoise noise_;
    uint64_t pointIndex_ = 0;
    mutable std::mutex countersMutex_;
    uint64_t scans_ = 0, points_ = 0;
};

}  // namespace livgm::drivers::sim
