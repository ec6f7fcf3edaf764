// SPDX-License-Identifier: MIT
#include "livgm/mapping/lio/motion_bootstrap.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <optional>
#include <unordered_set>

#include "livgm/mapping/lio/ieskf.hpp"

namespace livgm::mapping {
namespace {

double seconds(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

// The body's attitude along the IMU track, relative to the first sample: between two samples
// it turns at their mean rate (the same midpoint rule as the LIO's propagation).
class GyroTrack {
  public:
    explicit GyroTrack(const std::vector<ImuSample>& imu) : imu_(imu) {
        attitude_.push_back(Eigen::Matrix3d::Identity());
        for (size_t i = 0; i + 1 < imu_.size(); ++i) {
            attitude_.push_back(attitude_.back() *
                                expSo3(rate(i) * seconds(imu_[i + 1].stampNs - imu_[i].stampNs)));
        }
    }

    // The attitude at t of the body at b relative to the body at a: b's frame in a's.
    Eigen::Matrix3d between(int64_t a, int64_t b) const { return at(a).transpose() * at(b); }

  private:
    Eigen::Vector3d rate(size_t i) const { return 0.5 * (imu_[i].gyro + imu_[i + 1].gyro); }

    Eigen::Matrix3d at(int64_t t) const {
        const auto after = std::upper_bound(imu_.begin(), imu_.end(), t,
                                            [](int64_t s, const ImuSample& x) { return s < x.stampNs; });
        size_t i = static_cast<size_t>(std::max<std::ptrdiff_t>(after - imu_.begin() - 1, 0));
        i = std::min(i, imu_.size() - 2);
        return attitude_[i] * expSo3(rate(i) * seconds(t - imu_[i].stampNs));
    }

    const std::vector<ImuSample>& imu_;
    std::vector<Eigen::Matrix3d> attitude_;
};

// The IMU's motion from a to b in the body frame at a, gravity left out: the rotation, the
// position change that the specific force alone would give from rest (alpha) and the velocity
// change (beta).
struct Preintegrated {
    Eigen::Vector3d alpha = Eigen::Vector3d::Zero(), beta = Eigen::Vector3d::Zero();
    double dt = 0;
};

Preintegrated preintegrate(const std::vector<ImuSample>& imu, int64_t a, int64_t b) {
    Preintegrated out;
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    for (size_t i = 0; i + 1 < imu.size(); ++i) {
        const int64_t lo = std::max(imu[i].stampNs, a), hi = std::min(imu[i + 1].stampNs, b);
        if (hi <= lo) continue;
        const double h = seconds(hi - lo);
        const Eigen::Vector3d accel = 0.5 * (imu[i].accel + imu[i + 1].accel);
        const Eigen::Vector3d gyro = 0.5 * (imu[i].gyro + imu[i + 1].gyro);
        out.alpha += out.beta * h + 0.5 * r * accel * h * h;
        out.beta += r * accel * h;
        r = r * expSo3(gyro * h);
    }
    out.dt = seconds(b - a);
    return out;
}

// Scan k's points in the IMU frame at its end: turned by the gyro, moved by `velocity` (in the
// world, where the scan's end attitude is `rotation`), one per cell.
std::vector<TimedImuPoint> undistort(const BootstrapScan& scan, const GyroTrack& gyro,
                                     const Eigen::Matrix3d& rotation,
                                     const Eigen::Vector3d& velocity, double cellM) {
    const Eigen::Vector3d velocityAtEnd = rotation.transpose() * velocity;
    std::vector<TimedImuPoint> out;
    std::unordered_set<Eigen::Vector3i, VoxelKeyHash> cells;
    for (const auto& point : scan.points) {
        const Eigen::Matrix3d endFromPoint = gyro.between(scan.endNs, point.stampNs);
        const Eigen::Vector3d p =
            endFromPoint * point.p + velocityAtEnd * seconds(point.stampNs - scan.endNs);
        if (!cells.insert((p / cellM).array().floor().cast<int>()).second) continue;
        out.push_back({point.stampNs, p, endFromPoint * point.cov * endFromPoint.transpose()});
    }
    return out;
}

std::vector<UncertainPoint> toWorld(const std::vector<TimedImuPoint>& points,
                                    const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position,
                                    const Eigen::Matrix3d& rotationCov = Eigen::Matrix3d::Zero(),
                                    const Eigen::Matrix3d& positionCov = Eigen::Matrix3d::Zero()) {
    std::vector<UncertainPoint> world;
    world.reserve(points.size());
    for (const auto& point : points) {
        const Eigen::Matrix3d j = -rotation * skewSymmetric(point.p);
        const Eigen::Matrix3d noise = rotation * point.cov * rotation.transpose();
        world.push_back({rotation * point.p + position,
                         noise + j * rotationCov * j.transpose() + positionCov, noise});
    }
    return world;
}

// What the scans and the IMU together say of the motion (solveMotion below).
struct MotionSolution {
    std::vector<Eigen::Vector3d> velocities;
    Eigen::Matrix3d lastVelocityCov;
    Eigen::Vector3d gravity;
    Eigen::Matrix3d gravityCov = Eigen::Matrix3d::Zero();  // zero when it was fixed
};

struct Registration {
    std::vector<BootstrapPose> poses;
    std::vector<std::vector<TimedImuPoint>> points;  // each scan's, undistorted, at its end
    std::string why;                                  // empty when every scan registered
};

// Registers each scan to the map of the ones before it. With an earlier pass's solution the
// IMU predicts each pose (its velocities, gravity and the preintegrated motion) and the
// velocity undistorts; without, the last two poses give a constant velocity (zero for the
// first two scans, which the loose prior allows for).
Registration registerScans(const std::vector<BootstrapScan>& scans, const GyroTrack& gyro,
                           const std::vector<Preintegrated>& motion,
                           const MotionSolution* previousPass, const BootstrapConfig& config) {
    Registration out;
    VoxelMap map(config.map);
    for (size_t k = 0; k < scans.size(); ++k) {
        Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
        Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero();
        if (k > 0) {
            const BootstrapPose& previous = out.poses.back();
            const double dt = seconds(scans[k].endNs - previous.stampNs);
            rotation = previous.rotation * gyro.between(previous.stampNs, scans[k].endNs);
            if (previousPass) {
                velocity = previousPass->velocities[k];
                position = previous.position + previousPass->velocities[k - 1] * dt +
                           0.5 * previousPass->gravity * dt * dt +
                           previous.rotation * motion[k - 1].alpha;
            } else {
                if (k > 1) {
                    velocity = (previous.position - out.poses[k - 2].position) /
                               seconds(previous.stampNs - out.poses[k - 2].stampNs);
                }
                position = previous.position + velocity * dt;
            }
        } else if (previousPass) {
            velocity = previousPass->velocities[0];
        }
        auto points = undistort(scans[k], gyro, rotation, velocity, config.downsampleM);
        BootstrapPose pose{scans[k].endNs, rotation, position, Eigen::Matrix3d::Zero(),
                           points.size(), 0};
        if (k > 0) {
            // The gyro turns the last pose to within about 0.2 degrees over a scan (a bias it
            // does not know of, up to 0.01 rad/s); the place is a guess to about 20 cm in the
            // first pass, to about 3 cm once the IMU predicts it. A prior looser than that
            // widens every point's gate, and a sparse early map then offers wrong planes.
            NavState x;
            x.rotation = rotation;
            x.position = position;
            StateCov p = StateCov::Identity();
            p.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity() * 1e-5;
            p.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * (previousPass ? 1e-3 : 0.04);
            Ieskf registration(x, p, ImuNoise{});
            const auto result = registration.update(
                [&](const NavState& at) {
                    std::vector<PlaneConstraint> constraints;
                    const auto world = toWorld(points, at.rotation, at.position,
                                               p.block<3, 3>(0, 0), p.block<3, 3>(3, 3));
                    for (size_t i = 0; i < world.size(); ++i) {
                        if (const auto m = map.match(world[i])) {
                            constraints.push_back({points[i].p, m->normal, m->mean, m->variance});
                        }
                    }
                    return constraints;
                },
                config.maxIterations);
            pose.rotation = registration.state().rotation;
            pose.position = registration.state().position;
            pose.positionCov = registration.covariance().block<3, 3>(3, 3);
            pose.pointsUsed = result.constraints;
            if (result.constraints < config.minMatchedPoints) {
                out.why = "scan " + std::to_string(k) + " of the start matched only " +
                          std::to_string(result.constraints) + " points to the scans before it";
                return out;
            }
            // A scan that leaves a direction open (a blank wall ahead) places itself where the
            // guessed motion of the first pass puts it, and a motion solved from such poses is
            // as wrong as the guess; a start that ends just before one leaves the filter to meet
            // it unsettled. So there is no start here: the LIO tries again with the window
            // moved on. (Later passes keep the scans the first one accepted.)
            if (!previousPass && result.positionConditioning < config.minConditioning) {
                out.why = "scan " + std::to_string(k) + " of the start leaves a direction " +
                          "open (position conditioning " +
                          std::to_string(result.positionConditioning) + ")";
                return out;
            }
        }
        map.insert(toWorld(points, pose.rotation, pose.position));
        out.poses.push_back(pose);
        out.points.push_back(std::move(points));
    }
    return out;
}

// Velocities at each scan's end and gravity, in the frame of the poses, from
//   p[k+1] = p[k] + v[k] dt + g dt^2 / 2 + R[k] alpha[k]   (what the LiDAR saw)
//   v[k+1] = v[k] + g dt + R[k] beta[k]                      (what the IMU felt)
// each whitened by how well it is known: a direction the scans could not place (their
// registration covariance) weighs little, and the velocity the solution gives there is as
// uncertain as its covariance says. With `fixedGravity` gravity is not an unknown.

MotionSolution solveMotion(const std::vector<BootstrapPose>& poses,
                           const std::vector<Preintegrated>& motion,
                           const std::optional<Eigen::Vector3d>& fixedGravity) {
    // Beyond the registration's own covariance, a pose is good to about 1 cm (the map's own
    // errors); the IMU's velocity change over 0.1 s to about 2 cm/s (the LiDAR's attitude
    // error turns gravity's 1 m/s of it).
    constexpr double kPositionSigma = 0.01, kVelocitySigma = 0.02;
    const size_t n = poses.size();
    const Eigen::Index unknowns = static_cast<Eigen::Index>(3 * n + (fixedGravity ? 0 : 3));
    const Eigen::Index g = static_cast<Eigen::Index>(3 * n);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(6 * (n - 1)), unknowns);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(a.rows());
    const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
    for (size_t k = 0; k + 1 < n; ++k) {
        const Preintegrated& m = motion[k];
        const auto row = static_cast<Eigen::Index>(6 * k), vk = static_cast<Eigen::Index>(3 * k);
        const Eigen::Matrix3d positionCov = poses[k].positionCov + poses[k + 1].positionCov +
                                            kPositionSigma * kPositionSigma * identity;
        // Whitening: rows times L^-1 where L L^T is the covariance.
        const Eigen::Matrix3d wp =
            positionCov.llt().matrixL().solve(identity);
        const double wv = 1 / kVelocitySigma;
        Eigen::Vector3d position =
            poses[k + 1].position - poses[k].position - poses[k].rotation * m.alpha;
        Eigen::Vector3d velocity = poses[k].rotation * m.beta;
        a.block<3, 3>(row, vk) = wp * m.dt;
        a.block<3, 3>(row + 3, vk) = -wv * identity;
        a.block<3, 3>(row + 3, vk + 3) = wv * identity;
        if (fixedGravity) {
            position -= 0.5 * m.dt * m.dt * *fixedGravity;
            velocity += m.dt * *fixedGravity;
        } else {
            a.block<3, 3>(row, g) = wp * 0.5 * m.dt * m.dt;
            a.block<3, 3>(row + 3, g) = -wv * m.dt * identity;
        }
        b.segment<3>(row) = wp * position;
        b.segment<3>(row + 3) = wv * velocity;
    }
    const Eigen::MatrixXd normal = a.transpose() * a;
    const Eigen::LDLT<Eigen::MatrixXd> solver(normal);
    const Eigen::VectorXd x = solver.solve(a.transpose() * b);
    MotionSolution out;
    for (size_t k = 0; k < n; ++k) out.velocities.push_back(x.segment<3>(static_cast<Eigen::Index>(3 * k)));
    const Eigen::MatrixXd cov = solver.solve(Eigen::MatrixXd::Identity(unknowns, unknowns));
    out.lastVelocityCov = cov.block<3, 3>(static_cast<Eigen::Index>(3 * (n - 1)),
                                          static_cast<Eigen::Index>(3 * (n - 1)));
    out.gravity = fixedGravity ? *fixedGravity : Eigen::Vector3d(x.segment<3>(g));
    if (!fixedGravity) out.gravityCov = cov.block<3, 3>(g, g);
    return out;
}

}  // namespace

BootstrapResult bootstrapFromMotion(const std::vector<ImuSample>& imu,
                                    const std::vector<BootstrapScan>& scans, double gravityNorm,
                                    const BootstrapConfig& config) {
    BootstrapResult out;
    if (scans.size() < config.minScans || imu.size() < 2) {
        out.why = "only " + std::to_string(scans.size()) + " scans to start from";
        return out;
    }
    const GyroTrack gyro(imu);
    std::vector<Preintegrated> motion;
    for (size_t k = 0; k + 1 < scans.size(); ++k) {
        motion.push_back(preintegrate(imu, scans[k].endNs, scans[k + 1].endNs));
    }
    Registration registration;
    std::optional<MotionSolution> solution;
    // The first pass registers with a guessed constant velocity; the later ones predict each
    // pose from the IMU with the solved velocities and gravity, which holds the registration
    // where a sparse early map would let it slip, and undistorts with the solved velocity.
    for (int pass = 0; pass < 3; ++pass) {
        registration = registerScans(scans, gyro, motion, solution ? &*solution : nullptr, config);
        if (!registration.why.empty()) {
            out.why = registration.why;
            return out;
        }
        const MotionSolution free = solveMotion(registration.poses, motion, std::nullopt);
        out.gravityFound = free.gravity.norm();
        if (std::abs(out.gravityFound - gravityNorm) > config.gravityTolerance * gravityNorm) {
            out.why = "the start's scans and IMU agree on no gravity (" +
                      std::to_string(out.gravityFound) + " m/s^2 against " +
                      std::to_string(gravityNorm) + ")";
            return out;
        }
        solution = solveMotion(registration.poses, motion,
                               Eigen::Vector3d(free.gravity.normalized() * gravityNorm));
        solution->gravityCov = free.gravityCov;
    }
    const std::vector<Eigen::Vector3d>& velocities = solution->velocities;

    // The world: z up, against gravity; yaw and origin those of the first scan.
    const Eigen::Matrix3d align =
        Eigen::Quaterniond::FromTwoVectors(-solution->gravity, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    for (size_t k = 0; k < scans.size(); ++k) {
        BootstrapPose pose = registration.poses[k];
        pose.rotation = align * pose.rotation;
        pose.position = align * pose.position;
        out.registered.push_back(toWorld(registration.points[k], pose.rotation, pose.position));
        out.poses.push_back(pose);
    }
    out.velocity = align * velocities.back();
    out.velocityCov = align * solution->lastVelocityCov * align.transpose();
    out.gravityCov = align * solution->gravityCov * align.transpose();
    out.ok = true;
    return out;
}

}  // namespace livgm::mapping
