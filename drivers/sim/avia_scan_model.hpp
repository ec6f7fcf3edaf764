// SPDX-License-Identifier: MIT
// AviaScanModel: what an Avia-like LiDAR measures in the analytic world, shot by shot: the
// non-repetitive rosette over 70.4° × 77.2° on 6 lasers, each shot at its own time and pose.
// The in-process SimLidar and the protocol-level SimAvia share it.
#pragma once

#include <memory>
#include <optional>

#include "gaussian_noise.hpp"
#include "world_types.hpp"

namespace livgm::drivers::sim {

struct Shot {
    Eigen::Vector3d point;  // sensor frame, metres (range noise included)
    double reflectivity;    // 0..1
    int laser;
};

// What a beam fired along `dirSensor` (unit, sensor frame) at rig time `t` measures, seen from
// where the rig is at that instant. Shared by every LiDAR model.
std::optional<Shot> measureBeam(const World& world, const Eigen::Isometry3d& bodyFromSensor,
                                const Eigen::Vector3d& dirSensor, core::Stamp t, double maxRangeM,
                                double rangeNoiseM, GaussianNoise& noise);

// Thread-bound (the noise generator has state).
class AviaScanModel {
  public:
    AviaScanModel(std::shared_ptr<const World> world, const core::Extrinsic& extrinsic,
                  double maxRangeM, double rangeNoiseM, uint64_t seed);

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

// An Ouster OS1-128-like spinning LiDAR: 128 beams over 45° of elevation (+22.5° to −22.5°),
// 1024 columns per turn, all beams of a column fired together; shot n is beam n mod 128 of
// column n / 128. (The real sensor staggers its beams in azimuth; this one does not.)
class SpinningScanModel {
  public:
    static constexpr int kBeams = 128;
    static constexpr int kColumns = 1024;

    SpinningScanModel(std::shared_ptr<const World> world, const core::Extrinsic& extrinsic,
                      double maxRangeM, double rangeNoiseM, uint64_t seed);
    static Eigen::Vector3d direction(uint64_t n, int& beam);
    std::optional<Shot> measure(uint64_t n, core::Stamp t);

  private:
    std::shared_ptr<const World> world_;
    Eigen::Isometry3d bodyFromSensor_;
    double maxRangeM_, rangeNoiseM_;
    GaussianNoise noise_;
};

}  // namespace livgm::drivers::sim
