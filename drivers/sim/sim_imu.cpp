// SPDX-License-Identifier: MIT
#include "sim_imu.hpp"

#include <cmath>

namespace livgm::drivers::sim {

ImuMeasurementModel::ImuMeasurementModel(const core::ImuDescription& description,
                                         std::shared_ptr<const World> world)
    : description_(description),
      world_(std::move(world)),
      bodyFromImu_(toIsometry(description.extrinsic)),
      noise_(world_->seed() * 104729 + 2),
      // The walk starts from the offsets the IMU has at power-on.
      gyroBias_(description.turnOnBias.gyro.data()),
      accelBias_(description.turnOnBias.accel.data()) {}

ImuMeasurementModel::Reading ImuMeasurementModel::measure(core::Stamp stamp) {
    // Measured where the IMU sits: the lever arm adds its centripetal and tangential terms.
    const BodyMotion motion =
        world_->motionAt(stamp - description_.timeOffset, bodyFromImu_.translation());
    const Eigen::Matrix3d imuFromBody = bodyFromImu_.linear().transpose();
    // Biases wander as random walks (BMI088-like): σ per step = density · √Δt.
    const double dtRoot = std::sqrt(1.0 / description_.rateHz);
    for (int k = 0; k < 3; ++k) {
        gyroBias_[k] += noise_(description_.gyroBiasWalk * dtRoot);
        accelBias_[k] += noise_(description_.accelBiasWalk * dtRoot);
    }
    const Eigen::Vector3d gyro = imuFromBody * motion.angularVelocity + gyroBias_;
    const Eigen::Vector3d accel = imuFromBody * motion.specificForce + accelBias_;
    // Discrete white noise: density · √rate.
    const double sq = std::sqrt(description_.rateHz);
    Reading r;
    r.gyroSigma = description_.gyroNoise * sq, r.accelSigma = description_.accelNoise * sq;
    r.gyro = {gyro.x() + noise_(r.gyroSigma), gyro.y() + noise_(r.gyroSigma), gyro.z() + noise_(r.gyroSigma)};
    r.accel = {accel.x() + noise_(r.accelSigma), accel.y() + noise_(r.accelSigma),
               accel.z() + noise_(r.accelSigma)};
    return r;
}

SimImu::SimImu(const core::ImuDescription& description, std::shared_ptr<const World> world)
    : PeriodicDevice(description.name, periodOf(description.rateHz), world->clockOrigin()),
      description_(description),
      model_(description, world) {}

void SimImu::produce(core::Stamp stamp) {
    const ImuMeasurementModel::Reading r = model_.measure(stamp);
    auto imu = std::make_shared<core::Imu>();
    imu->header.stamp = stamp;
    imu->header.frameId = description_.frameId;
    imu->angularVelocity = {r.gyro.x(), r.gyro.y(), r.gyro.z()};
    imu->linearAcceleration = {r.accel.x(), r.accel.y(), r.accel.z()};
    for (int i = 0; i < 3; ++i) {
        imu->angularVelocityCovariance[i * 4] = r.gyroSigma * r.gyroSigma;
        imu->linearAccelerationCovariance[i * 4] = r.accelSigma * r.accelSigma;
    }
    imu->header.receiveTime = receiveTimeFor(stamp);
    ++samples_;
    bus().publish({description_.topic, std::move(imu)});
}

}  // namespace livgm::drivers::sim
