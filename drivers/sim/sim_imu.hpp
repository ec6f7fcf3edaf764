// SPDX-License-Identifier: MIT
// SimImu: the rig's motion as an IMU measures it, with white noise from the rig file.
#pragma once

#include <atomic>
#include <memory>

#include "gaussian_noise.hpp"
#include "livgm/drivers/periodic_device.hpp"
#include "world_types.hpp"

namespace livgm::drivers::sim {

// What an IMU mounted at the rig file's extrinsic measures at each sample: the world's motion
// at that point of the rig, biases wandering as random walks from the rig file's turn-on
// offsets, and white noise of the rig file's densities. Thread-bound (the noise generator has state); call once per sample, in order.
class ImuMeasurementModel {
  public:
    ImuMeasurementModel(const core::ImuDescription& description, std::shared_ptr<const World> world);
    struct Reading {
        Eigen::Vector3d gyro, accel;   // rad/s and m/s², in the IMU's frame
        double gyroSigma, accelSigma;  // of the white noise per sample
    };
    Reading measure(core::Stamp stamp);

  private:
    core::ImuDescription description_;
    std::shared_ptr<const World> world_;
    Eigen::Isometry3d bodyFromImu_;
    GaussianNoise noise_;
    Eigen::Vector3d gyroBias_, accelBias_;
};

class SimImu final : public PeriodicDevice {
  public:
    SimImu(const core::ImuDescription& description, std::shared_ptr<const World> world);
    std::map<std::string, uint64_t> counters() const override {
        return {{"samples", samples_.load()}};
    }

  private:
    void produce(core::Stamp stamp) override;

    core::ImuDescription description_;
    ImuMeasurementModel model_;
    std::atomic<uint64_t> samples_{0};
};

}  // namespace livgm::drivers::sim
