// SPDX-License-Identifier: MIT
// ScanModel: what a LiDAR measures in the synthetic world, shot by shot, each shot at its own
// time and pose. The scan pattern says where shot n points: the Avia's non-repetitive rosette
// over 70.4° × 77.2° on 6 lasers, or an Ouster OS1-128-like spinning pattern. The in-process
// SimLidar and the protocol-level SimAvia share it.
#pragma once

#include <memory>
#include <optional>

#include "gaussian_noise.hpp"
#include "world_types.hpp"

namespace livgm::drivers::sim {

struct Shot {
    Eigen::Vector3d point;  // sensor frame, metres (range noise included)
    double reflectivity;    // 0..1
    int line;               // the laser or beam that fired it
};

// Unit direction of shot `n` in the sensor frame (x forward) and the line that fires it.
using ScanPattern = Eigen::Vector3d (*)(uint64_t n, int& line);

// The Avia: a first-order model of its Risley prism pair. Each wedge prism deflects the beam by
// a fixed angle and turns at its own rate, so the beam's direction is the sum of two rotating
// vectors: a rose of petals through the centre that never closes (the rates are not in a
// rational ratio), so coverage keeps growing with integration time. The six lasers fire in
// turn (shot n by laser n mod 6, 240 000 shots a second) through the same prisms; their
// emitters sit in a line, so their tracks are the same rose displaced by each laser's offset.
// The constants and their sources are in avia_scan_model.cpp.
struct AviaPatternFacts {
    double prismHz[2];         // rotation rates of the two prisms
    double deflectionDeg;      // of each prism: the circle's radius is twice this
    double laserOffsetDeg[6];  // elevation offset of each laser's track
    double shotsPerSecond;
};
extern const AviaPatternFacts kAviaPattern;
// Direction of the beam of `laser` at time `t` seconds after the prisms' zero phase.
Eigen::Vector3d aviaDirection(double t, int laser);
Eigen::Vector3d aviaRosette(uint64_t n, int& laser);
// The Avia's other scan pattern (configuration key 2 = 1), a repetitive line over 70.4° × 4.5°:
// Livox publishes only that field of view; the sweep below is ours. The beams sweep the width
// at 10 Hz and dither vertically at 190 Hz, so the pattern repeats exactly every 0.1 s.
Eigen::Vector3d aviaRepetitiveLine(uint64_t n, int& laser);

// An OS1-128-like spinner: 128 beams over +22.5°..−22.5°, 1024 columns per turn, the beams of
// a column fired together; shot n is beam n mod 128 of column n / 128. (The real sensor
// staggers its beams in azimuth; this one does not.)
inline constexpr int kSpinningBeams = 128;
inline constexpr int kSpinningColumns = 1024;
Eigen::Vector3d spinning128(uint64_t n, int& beam);

// Thread-bound (the noise generator has state).
class ScanModel {
  public:
    ScanModel(ScanPattern pattern, std::shared_ptr<const World> world,
              const core::Extrinsic& extrinsic, double maxRangeM, double rangeNoiseM,
              uint64_t seed);

    // Shot `n`, measured at rig time `t`; empty when the beam returns nothing.
    std::optional<Shot> measure(uint64_t n, core::Stamp t);
    // The device switched its scan pattern (the Avia's configuration key 2).
    void setPattern(ScanPattern pattern);

    const World& world() const { return *world_; }

  private:
    ScanPattern pattern_;
    std::shared_ptr<const World> world_;
    Eigen::Isometry3d bodyFromSensor_;
    double maxRangeM_;
    double rangeNoiseM_;
    GaussianNoise noise_;
};

}  // namespace livgm::drivers::sim
