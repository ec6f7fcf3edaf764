// SPDX-License-Identifier: MIT
// AviaScanModel: what an Avia-like LiDAR measures in the analytic world, shot by shot: the
// non-repetitive rosette over 70.4° × 77.2° on 6 lasers, each shot at its own time and pose.
// The in-process SimLidar and the protocol-level SimAvia share it.
#pragma once

#include <memory>
#include <optional>

#include "world_types.hpp"
#include "gaussian_noise.hpp"

namespace livgm::drivers::sim {

struct Shot {
    Eigen::Vector3d point;  // sensor frame, metres (range noise included)
    double reflectivity;    // 0..1
    int laser;
};

// Thread-bound (the noise generator has state).
class AviaScanModel {
public:
    AviaScanModel(std::shared_ptr<const World> world, const core::Extrinsic& extrinsic, double maxRangeM,
                  double rangeNoiseM, uint64_t seed);

    // Unit direction of shot `n` in the sensor frame (x forward) and the laser that fires it.
    static Eigen::Vector3d direction(uint64_t n, int& laser);
    // Shot `n`, measured at rig time `t`; empty when the ray returns nothing.
    std::optional<Shot> measure(uint64_t n, core::Stamp t);

    const World& world() const { return *world_; }

private:
    std::shared_ptr<const World> world_;
    Eigen::Isometry3d bodyFromSensor_;
    double maxRangeM_;
    double rangeNoiseM_;
    GaussianNoise noise_;
};

}  // namespace livgm::drivers::sim
