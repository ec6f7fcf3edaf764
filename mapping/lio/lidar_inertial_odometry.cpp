// SPDX-License-Identifier: MIT
#include "livgm/mapping/lio/lidar_inertial_odometry.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <unordered_set>

namespace livgm::mapping {
namespace {

Eigen::Vector3d toEigen(const core::Vector3& v) { return {v.x, v.y, v.z}; }

// A scan point after undistortion, in the IMU frame at the end of the scan.
struct ScanPoint {
    Eigen::Vector3d imu;
    Eigen::Matrix3d cov;    // in the IMU frame
    Eigen::Matrix3d noise;  // the measurement's own share of cov (UncertainPoint::noise)
};

}  // namespace

LidarInertialOdometry::LidarInertialOdometry(LioConfig config)
    : config_(std::move(config)), map_(config_.map) {}

void LidarInertialOdometry::consume(const core::Message& message) {
    if (message.topic == config_.imuTopic) {
        if (const auto* imu = std::get_if<std::shared_ptr<const core::Imu>>(&message.payload)) {
            addImu(**imu);
        }
    } else if (message.topic == config_.lidarTopic) {
        if (const auto* cloud =
                std::get_if<std::shared_ptr<const core::PointCloud>>(&message.payload)) {
            addScan(**cloud);
        }
    }
}

void LidarInertialOdometry::addImu(const core::Imu& imu) {
    keepForSecondStart(imu, imu.header.stamp.nanoseconds());
    const ImuSample s{imu.header.stamp.nanoseconds(), toEigen(imu.linearAcceleration),
                      toEigen(imu.angularVelocity)};
    if (!s.accel.allFinite() || !s.gyro.allFinite()) {
        ++warnings_.imuGaps;  // a sample we cannot use is a gap in the IMU stream
        return;
    }
    if (haveImu_ && s.stampNs <= lastImu_.stampNs) {
        ++warnings_.imuBackwards;
        return;
    }
    if (haveImu_ && (s.stampNs - lastImu_.stampNs) * 1e-9 > config_.maxImuGapS) ++warnings_.imuGaps;
    imu_.push_back(s);
    if (!haveImu_) firstImuNs_ = s.stampNs;
    lastImu_ = s;
    haveImu_ = true;
    if (!filter_) initialise();
    processReadyScans();
    makeSecondStartIfDue();
}

void LidarInertialOdometry::addScan(const core::PointCloud& scan) {
    keepForSecondStart(scan, scan.header.stamp.nanoseconds());
    if (scan.points.empty()) {
        ++warnings_.emptyScans;
        return;
    }
    if (scan.header.stamp.nanoseconds() < lastScanEndNs_) {
        ++warnings_.scanBackwards;
        return;
    }
    uint32_t last = 0;
    for (const auto& p : scan.points) last = std::max(last, p.offsetNs);
    lastScanEndNs_ = scan.header.stamp.nanoseconds() + last;
    scans_.push_back({scan, lastScanEndNs_});
    processReadyScans();
    makeSecondStartIfDue();
}

void LidarInertialOdometry::processReadyScans() {
    while (!scans_.empty() && haveImu_) {
        const auto& [scan, end] = scans_.front();
        if (lastImu_.stampNs < end) return;  // wait for the IMU to cover the scan
        if (!filter_) {
            // Scans of the initialisation window wait for the filter, unless they pile up.
            if (scans_.size() <= kMaxWaitingScans) return;
            ++warnings_.scansWithoutImu;
        } else if (end <= filterTimeNs_) {
            // Taken while the IMU was initialising: if the rig stood still they are a good
            // first map, seen from the initial pose.
            if (startedStill_ && scan.header.stamp.nanoseconds() >= stillStartNs_) {
                insertAtInitialPose(scan);
            } else {
                ++warnings_.scansWithoutImu;
            }
        } else {
            processScan(scan, end);
        }
        scans_.pop_front();
    }
}

void LidarInertialOdometry::initialise() {
    // imu_ holds every sample since the first; stillFrom_ starts the current still run.
    const size_t newest = imu_.size() - 1;
    const auto seconds = [&](size_t a, size_t b) {
        return (imu_[b].stampNs - imu_[a].stampNs) * 1e-9;
    };
    if (newest > stillFrom_) {
        Eigen::Vector3d accel = Eigen::Vector3d::Zero(), gyro = Eigen::Vector3d::Zero();
        for (size_t i = stillFrom_; i < newest; ++i) accel += imu_[i].accel, gyro += imu_[i].gyro;
        const double n = static_cast<double>(newest - stillFrom_);
        const bool moved = (imu_[newest].gyro - gyro / n).norm() > config_.stillGyroRadS ||
                           (imu_[newest].accel - accel / n).norm() > config_.stillAccelMS2;
        if (moved) {
            // The run ends before this sample: long enough, it starts the filter.
            if (seconds(stillFrom_, newest - 1) >= config_.minStillSeconds) {
                return startFilter(stillFrom_, newest - 1, true);
            }
            stillFrom_ = newest;
        } else if (seconds(stillFrom_, newest) >= config_.initSeconds) {
            return startFilter(stillFrom_, newest, true);
        }
    }
    if (seconds(0, newest) >= config_.maxWaitForStillSeconds) {
        if (startFromMotion()) return;
        // The scans gave no start (a blank wall ahead, too few of them): the window moves on
        // and the next try comes with the scans of the next moments, until the rig has waited
        // maxWaitForMotionStartSeconds.
        if ((imu_[newest].stampNs - firstImuNs_) * 1e-9 < config_.maxWaitForMotionStartSeconds) {
            moveStartWindow(config_.movingStartRetrySeconds);
            ++warnings_.startRetries;
            return;
        }
        // A rig in motion whose scans gave no start: every sample of the wait, so that the
        // gait's accelerations (a step is about half a second, the sway twice that) average out.
        startFilter(0, newest, false);
    }
}

void LidarInertialOdometry::moveStartWindow(double seconds) {
    const int64_t keepFrom = imu_.front().stampNs + static_cast<int64_t>(seconds * 1e9);
    size_t drop = 0;
    while (drop + 1 < imu_.size() && imu_[drop].stampNs < keepFrom) ++drop;
    imu_.erase(imu_.begin(), imu_.begin() + static_cast<std::ptrdiff_t>(drop));
    stillFrom_ = stillFrom_ > drop ? stillFrom_ - drop : 0;
    while (!scans_.empty() &&
           scans_.front().scan.header.stamp.nanoseconds() < imu_.front().stampNs) {
        scans_.pop_front();
        ++warnings_.scansWithoutImu;
    }
}

bool LidarInertialOdometry::startFromMotion() {
    const auto started = std::chrono::steady_clock::now();
    const int64_t firstImu = imu_.front().stampNs, lastImu = imu_.back().stampNs;
    const Eigen::Matrix3d rIl = config_.imuFromLidar.linear();
    std::vector<BootstrapScan> scans;
    size_t covered = 0;  // waiting scans that end within the IMU's wait
    size_t beforeImu = 0;
    for (const auto& waiting : scans_) {
        if (waiting.endNs > lastImu) break;
        ++covered;
        const int64_t start = waiting.scan.header.stamp.nanoseconds();
        if (start < firstImu) {
            ++beforeImu;
            continue;
        }
        BootstrapScan scan{waiting.endNs, {}};
        for (const auto& lp : waiting.scan.points) {
            const auto point = usable(lp);
            if (!point) continue;
            scan.points.push_back(
                {start + lp.offsetNs, config_.imuFromLidar * *point,
                 rIl * lidarPointCovariance(*point, config_.rangeSigmaM, config_.bearingSigmaDeg) *
                     rIl.transpose()});
        }
        scans.push_back(std::move(scan));
    }
    BootstrapConfig bootstrap;
    bootstrap.map = config_.map;
    bootstrap.downsampleM = config_.downsampleM;
    bootstrap.minConditioning = config_.degenerateBelow;
    const double gravityNorm = config_.gravityMS2;
    const BootstrapResult result = bootstrapFromMotion(
        std::vector<ImuSample>(imu_.begin(), imu_.end()), scans, gravityNorm, bootstrap);
    if (!result.ok) {
        if (firstBootstrapFailure_.empty()) firstBootstrapFailure_ = result.why;
        warnings_.bootstrapFailure = result.why == firstBootstrapFailure_
                                         ? result.why
                                         : firstBootstrapFailure_ + "; then " + result.why;
        return false;
    }

    NavState x;
    x.rotation = result.poses.back().rotation;
    x.position = result.poses.back().position;
    x.velocity = result.velocity;
    x.gravity = Eigen::Vector3d(0, 0, -gravityNorm);
    StateCov p = StateCov::Zero();
    // The registrations fix attitude and place well (about 0.5 degrees, 1 cm), the velocity
    // as well as the solution says (poorly along a direction the scans left open, where the
    // filter must find it later); the biases are unknown, as on any moving start.
    p.block<3, 3>(0, 0).diagonal().setConstant(1e-4);
    p.block<3, 3>(3, 3).diagonal().setConstant(1e-4);
    p.block<3, 3>(6, 6) = result.velocityCov + 1e-4 * Eigen::Matrix3d::Identity();
    p.block<3, 3>(9, 9).diagonal().setConstant(1e-4);
    p.block<3, 3>(12, 12).diagonal().setConstant(1e-4);
    // Gravity's direction is as uncertain as the solution says; its size is given.
    Eigen::Matrix3d gravityCov = result.gravityCov;
    gravityCov.row(2).setZero();
    gravityCov.col(2).setZero();
    p.block<3, 3>(15, 15) = gravityCov + 1e-4 * Eigen::Matrix3d::Identity();
    // Velocity, gravity and the accelerometer's bias come from a second or two of walking, and
    // what they get wrong the IMU would carry on: until the scans have settled them, its
    // specific force is trusted less, so that the scans correct the motion.
    ImuNoise settling = config_.imu;
    settling.accelSigma = config_.movingStartAccelSigma;
    filter_.emplace(x, p, settling);
    settledAtNs_ =
        result.poses.back().stampNs + static_cast<int64_t>(config_.movingStartSettleSeconds * 1e9);
    if (warnings_.abandonedStarts < uint64_t(std::max(config_.maxAbandonedStarts, 0)))
        abandonableUntilNs_ = result.poses.back().stampNs +
                              static_cast<int64_t>(config_.abandonStartWithinSeconds * 1e9);
    startedStill_ = false;
    stopKeeping();  // a start from motion has its own way to settle (movingStartAccelSigma)
    warnings_.movingStart = true;
    warnings_.startedFromScans = true;
    warnings_.scansWithoutImu += beforeImu;
    const double perScan =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() /
        static_cast<double>(result.poses.size());
    for (size_t k = 0; k < result.poses.size(); ++k) {
        const BootstrapPose& pose = result.poses[k];
        map_.insert(result.registered[k]);
        keepPoints(result.registered[k]);
        Eigen::Isometry3d worldFromImu = Eigen::Isometry3d::Identity();
        worldFromImu.linear() = pose.rotation;
        worldFromImu.translation() = pose.position;
        trajectory_.push_back({pose.stampNs, worldFromImu * config_.bodyFromImu.inverse()});
        ScanStats stats;
        stats.stampNs = pose.stampNs;
        stats.seconds = perScan;
        stats.pointsIn = pose.pointsIn;
        stats.pointsUsed = pose.pointsUsed;
        stats_.push_back(stats);
    }
    mapEmpty_ = false;
    filterTimeNs_ = result.poses.back().stampNs;
    // The propagation starts from the sample at or just before the filter's time.
    while (imu_.size() > 1 && imu_[1].stampNs <= filterTimeNs_) imu_.pop_front();
    scans_.erase(scans_.begin(), scans_.begin() + static_cast<std::ptrdiff_t>(covered));
    return true;
}

// The mean specific force over imu_[first..last], each sample turned into the body frame of
// the last one by the gyro: on a moving rig the body turns during the window, and averaging
// in the turning frame would smear gravity's direction. (Still, the turning is noise.)
Eigen::Vector3d LidarInertialOdometry::meanSpecificForceAtLast(size_t first, size_t last) const {
    Eigen::Matrix3d lastFromSample = Eigen::Matrix3d::Identity();
    Eigen::Vector3d sum = imu_[last].accel;
    for (size_t i = last; i-- > first;) {
        const double dt = (imu_[i + 1].stampNs - imu_[i].stampNs) * 1e-9;
        lastFromSample = lastFromSample * expSo3(-0.5 * (imu_[i].gyro + imu_[i + 1].gyro) * dt);
        sum += lastFromSample * imu_[i].accel;
    }
    return sum / static_cast<double>(last - first + 1);
}

void LidarInertialOdometry::startFilter(size_t first, size_t last, bool still) {
    Eigen::Vector3d accel = meanSpecificForceAtLast(first, last), gyro = Eigen::Vector3d::Zero();
    for (size_t i = first; i <= last; ++i) gyro += imu_[i].gyro;
    gyro /= static_cast<double>(last - first + 1);

    NavState x;
    // At rest the accelerometer measures -gravity: it points up. Yaw is free; keep it zero.
    x.rotation =
        Eigen::Quaterniond::FromTwoVectors(accel, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    // A still rig's accelerometer reads gravity plus its own offset. Along the vertical the two
    // part by gravity's known size (a 20 mg offset there had gone into gravity, 1 % too large,
    // and the filter unlearnt it over a minute); across it the offset only tilts the start, and
    // the filter finds it once the rig turns. A rig that moves gives neither, nor a gyro bias.
    x.gravity = Eigen::Vector3d(0, 0, -(still ? config_.gravityMS2 : accel.norm()));
    if (still) {
        x.gyroBias = gyro;
        x.accelBias = accel.normalized() * (accel.norm() - config_.gravityMS2);
        if (learntAccelBias_) {
            // The second start: the offset the first one learnt, and the tilt it leaves.
            x.accelBias = *learntAccelBias_;
            x.rotation = Eigen::Quaterniond::FromTwoVectors(accel - x.accelBias, Eigen::Vector3d::UnitZ())
                             .toRotationMatrix();
        } else if (keeping_) {
            secondStartFromNs_ = imu_[last].stampNs;
        }
    } else {
        stopKeeping();
    }
    startedStill_ = still;
    warnings_.movingStart = !still;
    stillStartNs_ = imu_[first].stampNs;
    StateCov p = StateCov::Zero();
    // Tilt from gravity; yaw defines the world. On a moving rig the mean acceleration (a turn:
    // v²/r, about 0.7 m/s² at 1 m/s and 45 °/s) tilts that gravity by a few degrees.
    const double tiltVariance = still ? 1e-3 : 1e-2;
    p.block<3, 3>(0, 0).diagonal() << tiltVariance, tiltVariance, 1e-6;
    p.block<3, 3>(3, 3).diagonal().setConstant(1e-6);    // the origin of the world
    // An IMU cannot tell still from a steady pace: even a "still" start may be moving slowly
    // (the first steps of a walk-off); the scans find out.
    p.block<3, 3>(6, 6).diagonal().setConstant(still ? 0.25 : 1.0);
    p.block<3, 3>(9, 9).diagonal().setConstant(still ? 1e-6 : 1e-4);
    p.block<3, 3>(12, 12).diagonal().setConstant(1e-4);
    // Gravity's size and direction come from the accelerometer average; from a still rig the
    // filter refines them only a little, or it would trade tilt for gravity. A moving rig's
    // average holds its accelerations too (a few degrees of tilt): there the scans must find it.
    p.block<3, 3>(15, 15).diagonal().setConstant(still ? 1e-4 : 1e-2);
    filter_.emplace(x, p, config_.imu);
    filterTimeNs_ = imu_[last].stampNs;
    // The last sample of the window starts the propagation; later ones are still to come.
    imu_.erase(imu_.begin(), imu_.begin() + static_cast<std::ptrdiff_t>(last));
}

std::optional<Eigen::Vector3d> LidarInertialOdometry::usable(const core::LidarPoint& p) {
    const Eigen::Vector3d lidar(p.x, p.y, p.z);
    if (!lidar.allFinite()) {
        ++warnings_.nanPoints;
        return std::nullopt;
    }
    if (lidar.norm() < config_.blindM) return std::nullopt;
    return lidar;
}

void LidarInertialOdometry::insertAtInitialPose(const core::PointCloud& scan) {
    const NavState& x = filter_->state();
    std::vector<UncertainPoint> world;
    for (const auto& lp : scan.points) {
        const auto point = usable(lp);
        if (!point) continue;
        const Eigen::Vector3d& lidar = *point;
        const Eigen::Matrix3d r = x.rotation * config_.imuFromLidar.linear();
        const Eigen::Matrix3d cov =
            r * lidarPointCovariance(lidar, config_.rangeSigmaM, config_.bearingSigmaDeg) *
            r.transpose();
        world.push_back({x.rotation * (config_.imuFromLidar * lidar) + x.position, cov, cov});
    }
    map_.insert(world);
    keepPoints(world);
    mapEmpty_ = world.empty() && mapEmpty_;
}

void LidarInertialOdometry::keepPoints(const std::vector<UncertainPoint>& world) {
    if (config_.keptPointsCellM <= 0) return;
    for (const auto& w : world) {
        const Eigen::Vector3i cell = (w.p / config_.keptPointsCellM).array().floor().cast<int>();
        if (keptCells_.insert(cell).second) keptPoints_.push_back(w.p.cast<float>());
    }
}

std::vector<LidarInertialOdometry::PoseAt> LidarInertialOdometry::propagateTo(int64_t untilNs) {
    std::vector<PoseAt> poses;
    const auto record = [&](const Eigen::Vector3d& accel, const Eigen::Vector3d& gyro) {
        const NavState& x = filter_->state();
        poses.push_back({filterTimeNs_, x.rotation, x.position, x.velocity,
                         x.rotation * (accel - x.accelBias) + x.gravity, gyro - x.gyroBias});
    };
    // imu_.front() is the sample at or just before filterTimeNs_.
    ImuSample previous = imu_.front();
    while (imu_.size() > 1 && imu_[1].stampNs <= untilNs) {
        const ImuSample& next = imu_[1];
        const Eigen::Vector3d accel = 0.5 * (previous.accel + next.accel);
        const Eigen::Vector3d gyro = 0.5 * (previous.gyro + next.gyro);
        record(accel, gyro);
        const double dt = (next.stampNs - filterTimeNs_) * 1e-9;
        filter_->predict(accel, gyro, dt);
        if (next.stampNs - previous.stampNs > config_.maxImuGapS * 1e9) {
            // Across a hole in the IMU stream the motion was guessed (the average of the samples
            // either side): say how little that is known, so the scans can pull the pose back.
            const double gap = (next.stampNs - previous.stampNs) * 1e-9;
            filter_->inflate(kGapRotationRate * gap, kGapSpeed * gap, kGapAcceleration * gap);
        }
        filterTimeNs_ = next.stampNs;
        previous = next;
        imu_.pop_front();
    }
    record(previous.accel, previous.gyro);
    if (untilNs > filterTimeNs_) {
        const double dt = (untilNs - filterTimeNs_) * 1e-9;
        filter_->predict(previous.accel, previous.gyro, dt);
        // Past the last sample by more than a sample period: the IMU is behind or missing.
        if (untilNs - previous.stampNs > config_.maxImuGapS * 1e9) {
            filter_->inflate(kGapRotationRate * dt, kGapSpeed * dt, kGapAcceleration * dt);
        }
        filterTimeNs_ = untilNs;
        record(previous.accel, previous.gyro);
    }
    return poses;
}

void LidarInertialOdometry::abandonStart(const std::string& why) {
    ++warnings_.abandonedStarts;
    warnings_.abandonedWhy = why;
    filter_.reset();
    map_ = VoxelMap(config_.map);
    mapEmpty_ = true;
    trajectory_.clear();
    stats_.clear();
    keptPoints_.clear();
    keptCells_.clear();
    settledAtNs_ = 0;
    abandonableUntilNs_ = 0;
    // The IMU left (from the scan's end on) starts the next wait, with a wait of its own; the
    // scan itself is dropped by the caller, the ones after it wait for the new start.
    stillFrom_ = 0;
    firstImuNs_ = imu_.front().stampNs;
}

void LidarInertialOdometry::processScan(const core::PointCloud& scan, int64_t endNs) {
    const auto started = std::chrono::steady_clock::now();
    ScanStats stats;
    const int64_t start = scan.header.stamp.nanoseconds();
    if (settledAtNs_ && endNs > settledAtNs_) {
        filter_->setNoise(config_.imu);
        settledAtNs_ = 0;
    }
    const auto poses = propagateTo(endNs);
    const NavState& end = filter_->state();
    const Eigen::Matrix3d velocityCovImu =
        end.rotation.transpose() * filter_->covariance().block<3, 3>(6, 6) * end.rotation;
    stats.stampNs = filterTimeNs_;

    // Undistort every point into the IMU frame at the end of the scan, keeping one per cell.
    std::vector<ScanPoint> points;
    std::unordered_set<Eigen::Vector3i, VoxelKeyHash> cells;
    const Eigen::Matrix3d rIl = config_.imuFromLidar.linear();
    size_t k = 0;
    for (const auto& lp : scan.points) {
        const auto point = usable(lp);
        if (!point) continue;
        const Eigen::Vector3d& lidar = *point;
        ++stats.pointsIn;
        const int64_t t = start + lp.offsetNs;
        // Points come in time order; walk the poses along with them.
        while (k + 1 < poses.size() && poses[k + 1].stampNs <= t) ++k;
        while (k > 0 && poses[k].stampNs > t) --k;
        const PoseAt& at = poses[k];
        const double dt = (t - at.stampNs) * 1e-9;
        const Eigen::Matrix3d r = at.rotation * expSo3(at.gyro * dt);
        const Eigen::Vector3d p = at.position + at.velocity * dt + 0.5 * at.accelWorld * dt * dt;
        const Eigen::Vector3d world = r * (config_.imuFromLidar * lidar) + p;
        const Eigen::Vector3d imu = end.rotation.transpose() * (world - end.position);
        const Eigen::Vector3i cell = (imu / config_.downsampleM).array().floor().cast<int>();
        if (!cells.insert(cell).second) continue;
        const Eigen::Matrix3d noise =
            rIl * lidarPointCovariance(lidar, config_.rangeSigmaM, config_.bearingSigmaDeg) *
            rIl.transpose();
        Eigen::Matrix3d cov = noise;
        // The point was moved to the end of the scan with the velocity the filter has: what it
        // does not know of it (much, at a start) the point does not know of its place.
        const double beforeEnd = (endNs - t) * 1e-9;
        cov += beforeEnd * beforeEnd * velocityCovImu;
        points.push_back({imu, cov, noise});
    }

    // World points with their covariance: the point's own and, through the pose's uncertainty,
    // what the pose does not know (wide after an IMU gap, so that the match gates open). Only
    // the map keeps the measurement's share apart (its plane fits take it out); matching does
    // not use it, so the filter's iterations leave it zero.
    const auto toWorld = [&](const NavState& x, bool withPoseUncertainty, bool forTheMap) {
        const StateCov p = withPoseUncertainty ? filter_->covariance() : StateCov::Zero();
        const Eigen::Matrix3d rotationCov = p.block<3, 3>(0, 0);
        const Eigen::Matrix3d positionCov = p.block<3, 3>(3, 3);
        std::vector<UncertainPoint> world;
        world.reserve(points.size());
        for (const auto& sp : points) {
            const Eigen::Matrix3d j = -x.rotation * skewSymmetric(sp.imu);
            world.push_back({x.rotation * sp.imu + x.position,
                             x.rotation * sp.cov * x.rotation.transpose() +
                                 j * rotationCov * j.transpose() + positionCov,
                             forTheMap ? PointNoise(x.rotation * sp.noise * x.rotation.transpose())
                                       : PointNoise()});
        }
        return world;
    };
    if (!mapEmpty_ && !points.empty()) {
        const auto result = filter_->update(
            [&](const NavState& x) {
                std::vector<PlaneConstraint> constraints;
                const auto world = toWorld(x, true, false);
                for (size_t i = 0; i < world.size(); ++i) {
                    if (const auto m = map_.match(world[i])) {
                        constraints.push_back({points[i].imu, m->normal, m->mean, m->variance});
                    }
                }
                return constraints;
            },
            config_.maxIterations);
        stats.iterations = result.iterations;
        stats.pointsUsed = result.constraints;
        stats.positionConditioning = result.positionConditioning;
        stats.degenerate =
            result.constraints > 0 && result.positionConditioning < config_.degenerateBelow;
        if (result.constraints == 0) ++warnings_.unmatchedScans;
        if (abandonableUntilNs_ && endNs <= abandonableUntilNs_ && result.constraints > 0 &&
            result.positionConditioning < config_.abandonStartBelow) {
            char why[160];
            std::snprintf(why, sizeof why,
                          "the scan %.1f s after the start from motion fixes almost no direction "
                          "(position conditioning %.4f)",
                          config_.abandonStartWithinSeconds - (abandonableUntilNs_ - endNs) * 1e-9,
                          result.positionConditioning);
            return abandonStart(why);
        }
    }
    if (abandonableUntilNs_ && endNs > abandonableUntilNs_) abandonableUntilNs_ = 0;
    // Into the map the points go with the pose's uncertainty too (VoxelMap does the same): a
    // plane built while the pose was poorly known must not claim more than it knows. The first
    // scan of an empty map defines the world, so its pose is exact by definition.
    const auto registered = toWorld(filter_->state(), !mapEmpty_, true);
    map_.insert(registered);
    keepPoints(registered);
    mapEmpty_ = false;
    if (config_.evictEvery > 0 && stats_.size() % config_.evictEvery == 0) {
        map_.evictFarFrom(filter_->state().position);
    }

    Eigen::Isometry3d worldFromImu = Eigen::Isometry3d::Identity();
    worldFromImu.linear() = filter_->state().rotation;
    worldFromImu.translation() = filter_->state().position;
    trajectory_.push_back({filterTimeNs_, worldFromImu * config_.bodyFromImu.inverse()});
    stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    stats_.push_back(stats);
}

}  // namespace livgm::mapping
