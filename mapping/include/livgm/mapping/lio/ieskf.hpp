// SPDX-License-Identifier: MIT
// The error-state Kalman filter of the LIO, in the style of FAST-LIO2: the IMU drives the state
// forward; an iterated update fits the scan's points to the map's planes. The state is the IMU's
// pose, velocity, the two biases and gravity, all in the world frame (z up at the start).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace livgm::mapping {

// Noise densities of the IMU. The defaults are close to the BMI088 data sheet's (gyro
// 0.014 deg/s/sqrt(Hz) = 2.4e-4 rad/s/sqrt(Hz), accelerometer 175 ug/sqrt(Hz) = 1.7e-3
// m/s^2/sqrt(Hz)), a little above for the model's own errors. Inflating them much costs
// accuracy where the scene leaves a direction unconstrained: there only the IMU carries the
// pose (in a courtyard whose facades were perfectly flat, walks that saw only the ground and
// one facade for seconds: 2-5 cm ATE at these values, 10-15 cm at ten times them).
struct ImuNoise {
    double gyroSigma = 4e-4;      // rad/s/sqrt(Hz)
    double accelSigma = 2e-3;     // m/s^2/sqrt(Hz)
    double gyroBiasWalk = 1e-5;   // rad/s^2/sqrt(Hz)
    double accelBiasWalk = 1e-4;  // m/s^3/sqrt(Hz)
};

struct NavState {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // IMU -> world
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Vector3d gyroBias = Eigen::Vector3d::Zero();
    Eigen::Vector3d accelBias = Eigen::Vector3d::Zero();
    Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);
};

// Error state order: rotation, position, velocity, gyro bias, accel bias, gravity.
inline constexpr int kStateDim = 18;
using StateCov = Eigen::Matrix<double, kStateDim, kStateDim>;
using StateVec = Eigen::Matrix<double, kStateDim, 1>;

// One point-to-plane constraint for the update: the point in the IMU frame, the plane in the
// world, and the residual's variance.
struct PlaneConstraint {
    Eigen::Vector3d pointImu;
    Eigen::Vector3d normal;
    Eigen::Vector3d planePoint;
    double variance;
};

struct UpdateResult {
    int iterations = 0;
    size_t constraints = 0;
    // Smallest over largest eigenvalue of the position information: near 0 when the scene
    // leaves a direction unconstrained (a corridor's axis).
    double positionConditioning = 0;
    Eigen::Vector3d weakestDirection = Eigen::Vector3d::Zero();
};

class Ieskf {
  public:
    Ieskf(const NavState& initial, const StateCov& covariance, const ImuNoise& noise);

    // Moves the state forward by dt with one IMU sample (specific force, angular rate).
    void predict(const Eigen::Vector3d& accel, const Eigen::Vector3d& gyro, double dt);

    // Adds uncertainty the IMU could not account for (a gap in its samples): standard
    // deviations of rotation (rad), position (m) and velocity (m/s).
    void inflate(double rotationSigma, double positionSigma, double velocitySigma);

    // Iterated update: `match` is called with each iteration's state and returns the
    // constraints found for it (points re-matched as the pose moves).
    template <typename MatchFn>
    UpdateResult update(MatchFn&& match, int maxIterations);

    void setNoise(const ImuNoise& noise) { noise_ = noise; }
    const NavState& state() const { return x_; }
    const StateCov& covariance() const { return P_; }

  private:
    // One Gauss-Newton step of the iterated update from the prediction (state and covariance);
    // the covariance becomes that of this step's linearisation. Returns the step's size.
    double step(const NavState& predicted, const StateCov& prior,
                const std::vector<PlaneConstraint>& constraints, UpdateResult& result);

    NavState x_;
    StateCov P_;
    ImuNoise noise_;
};

Eigen::Matrix3d expSo3(const Eigen::Vector3d& w);
Eigen::Matrix3d skewSymmetric(const Eigen::Vector3d& v);  // [v]x: skewSymmetric(a) * b = a x b
Eigen::Vector3d logSo3(const Eigen::Matrix3d& r);

template <typename MatchFn>
UpdateResult Ieskf::update(MatchFn&& match, int maxIterations) {
    const NavState predicted = x_;
    const StateCov prior = P_;
    UpdateResult result;
    for (int i = 0; i < maxIterations; ++i) {
        const std::vector<PlaneConstraint> constraints = match(x_);
        result.constraints = constraints.size();
        if (constraints.empty()) break;
        result.iterations = i + 1;
        // Converged: the step is under about 0.05 deg and 1 mm.
        if (step(predicted, prior, constraints, result) < 1e-3) break;
    }
    return result;
}

}  // namespace livgm::mapping
