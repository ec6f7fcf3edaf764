// SPDX-License-Identifier: MIT
// The LIO's second start (LioConfig::secondStartAfterSeconds): the first seconds of a still
// start made again, once the filter has learnt the accelerometer's offset across the vertical.
#include <algorithm>
#include <chrono>

#include "livgm/core/units.hpp"
#include "livgm/mapping/lio/lidar_inertial_odometry.hpp"

namespace livgm::mapping {
using core::kMilliG;

void LidarInertialOdometry::keepForSecondStart(KeptMessage message, int64_t stampNs) {
    if (!keeping_) return;
    if (keptFromNs_ < 0) keptFromNs_ = stampNs;
    // A still start comes within maxWaitForStillSeconds of the first sample, and its second
    // start secondStartAfterSeconds later; a stream that gets neither (no IMU, no stillness
    // and no start from the scans yet) is not kept for longer.
    const double limit =
        config_.maxWaitForStillSeconds +
        std::max(config_.secondStartAfterSeconds, config_.secondStartLatestSeconds) + 1;
    if (config_.secondStartAfterSeconds <= 0 || (stampNs - keptFromNs_) * 1e-9 > limit) {
        stopKeeping();
        return;
    }
    kept_.push_back(std::move(message));
}

void LidarInertialOdometry::stopKeeping() {
    keeping_ = false;
    secondStartFromNs_ = 0;
    std::vector<KeptMessage>().swap(kept_);
}

bool LidarInertialOdometry::learntTheAccelBias() {
    const NavState& x = filter_->state();
    const Eigen::Vector3d up = x.rotation.transpose() * -x.gravity.normalized();
    const Eigen::Vector3d across = x.accelBias - up * up.dot(x.accelBias);
    recentAccelBias_.emplace_back(filterTimeNs_, across);
    const auto window = static_cast<int64_t>(config_.secondStartSettledSeconds * 1e9);
    while (recentAccelBias_.size() > 1 && recentAccelBias_[1].first <= filterTimeNs_ - window)
        recentAccelBias_.pop_front();
    const double ran = (filterTimeNs_ - secondStartFromNs_) * 1e-9;
    if (ran >= config_.secondStartLatestSeconds) return true;
    if (ran < config_.secondStartAfterSeconds ||
        recentAccelBias_.front().first > filterTimeNs_ - window)
        return false;
    double moved = 0;
    for (const auto& [t, bias] : recentAccelBias_) moved = std::max(moved, (bias - across).norm());
    return moved < config_.secondStartSettledMg * kMilliG;
}

void LidarInertialOdometry::makeSecondStartIfDue() {
    if (!secondStartFromNs_ || !filter_ || filterTimeNs_ <= lastBiasLookNs_) return;
    lastBiasLookNs_ = filterTimeNs_;
    if (!learntTheAccelBias()) return;
    const auto started = std::chrono::steady_clock::now();
    const Eigen::Vector3d learnt = filter_->state().accelBias;
    const double replayed = (filterTimeNs_ - keptFromNs_) * 1e-9;
    std::vector<KeptMessage> messages = std::move(kept_);
    // Everything the first start built goes: map, trajectory, points, counts. The same messages
    // then make them again (and count the same warnings), from a start that knows the offset.
    *this = LidarInertialOdometry(config_);
    keeping_ = false;
    learntAccelBias_ = learnt;
    for (const KeptMessage& message : messages) {
        if (const auto* imu = std::get_if<core::Imu>(&message)) {
            addImu(*imu);
        } else {
            addScan(std::get<core::PointCloud>(message));
        }
    }
    SecondStartReport report;
    report.firstStartAccelBiasMg = learnt / kMilliG;
    report.replayedSeconds = replayed;
    report.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    secondStart_ = report;
}

}  // namespace livgm::mapping
