// SPDX-License-Identifier: MIT
#include "livgm/mapping/lio/ieskf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace livgm::mapping {
Eigen::Matrix3d skewSymmetric(const Eigen::Vector3d& v) {
    Eigen::Matrix3d m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
}

Eigen::Matrix3d expSo3(const Eigen::Vector3d& w) {
    const double angle = w.norm();
    if (angle < 1e-12) return Eigen::Matrix3d::Identity() + skewSymmetric(w);
    return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Eigen::Vector3d logSo3(const Eigen::Matrix3d& r) {
    const Eigen::AngleAxisd aa(r);
    return aa.angle() * aa.axis();
}

Ieskf::Ieskf(const NavState& initial, const StateCov& covariance, const ImuNoise& noise)
    : x_(initial), P_(covariance), noise_(noise) {}

void Ieskf::predict(const Eigen::Vector3d& accel, const Eigen::Vector3d& gyro, double dt) {
    const Eigen::Vector3d w = gyro - x_.gyroBias;
    const Eigen::Vector3d a = accel - x_.accelBias;
    const Eigen::Vector3d worldAccel = x_.rotation * a + x_.gravity;

    // Error-state transition (rotation error on the right, in the IMU frame).
    StateCov f = StateCov::Identity();
    f.block<3, 3>(0, 0) = expSo3(-w * dt);
    f.block<3, 3>(0, 9) = -Eigen::Matrix3d::Identity() * dt;
    f.block<3, 3>(3, 6) = Eigen::Matrix3d::Identity() * dt;
    f.block<3, 3>(6, 0) = -x_.rotation * skewSymmetric(a) * dt;
    f.block<3, 3>(6, 12) = -x_.rotation * dt;
    f.block<3, 3>(6, 15) = Eigen::Matrix3d::Identity() * dt;

    StateCov q = StateCov::Zero();
    q.block<3, 3>(0, 0).diagonal().setConstant(noise_.gyroSigma * noise_.gyroSigma * dt);
    q.block<3, 3>(6, 6).diagonal().setConstant(noise_.accelSigma * noise_.accelSigma * dt);
    q.block<3, 3>(9, 9).diagonal().setConstant(noise_.gyroBiasWalk * noise_.gyroBiasWalk * dt);
    q.block<3, 3>(12, 12).diagonal().setConstant(noise_.accelBiasWalk * noise_.accelBiasWalk * dt);
    P_ = f * P_ * f.transpose() + q;

    x_.position += x_.velocity * dt + 0.5 * worldAccel * dt * dt;
    x_.velocity += worldAccel * dt;
    x_.rotation = x_.rotation * expSo3(w * dt);
}

void Ieskf::inflate(double rotationSigma, double positionSigma, double velocitySigma) {
    P_.block<3, 3>(0, 0).diagonal().array() += rotationSigma * rotationSigma;
    P_.block<3, 3>(3, 3).diagonal().array() += positionSigma * positionSigma;
    P_.block<3, 3>(6, 6).diagonal().array() += velocitySigma * velocitySigma;
}

double Ieskf::step(const NavState& predicted, const StateCov& prior,
                   const std::vector<PlaneConstraint>& constraints, UpdateResult& result) {
    // Only rotation and position enter a point-to-plane residual, so the information from the
    // points is a 6x6 block: H^T W H and H^T W r are summed point by point.
    Eigen::Matrix<double, 6, 6> hwh = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> hwr = Eigen::Matrix<double, 6, 1>::Zero();
    for (const auto& c : constraints) {
        const Eigen::Vector3d world = x_.rotation * c.pointImu + x_.position;
        const double r = c.normal.dot(world - c.planePoint);
        Eigen::Matrix<double, 1, 6> h;
        h.head<3>() = -(c.normal.transpose() * x_.rotation * skewSymmetric(c.pointImu));
        h.tail<3>() = c.normal.transpose();
        const double w = 1.0 / c.variance;
        hwh += h.transpose() * w * h;
        hwr += h.transpose() * w * r;
    }
    // How far the iterate is from the prediction, in error-state coordinates.
    StateVec dx;
    dx.segment<3>(0) = logSo3(predicted.rotation.transpose() * x_.rotation);
    dx.segment<3>(3) = x_.position - predicted.position;
    dx.segment<3>(6) = x_.velocity - predicted.velocity;
    dx.segment<3>(9) = x_.gyroBias - predicted.gyroBias;
    dx.segment<3>(12) = x_.accelBias - predicted.accelBias;
    dx.segment<3>(15) = x_.gravity - predicted.gravity;

    StateCov information = prior.inverse();
    const StateVec priorPull = -information * dx;
    information.topLeftCorner<6, 6>() += hwh;
    StateVec rhs = priorPull;
    rhs.head<6>() -= hwr;
    const Eigen::LDLT<StateCov> solver(information);
    const StateVec delta = solver.solve(rhs);

    x_.rotation = x_.rotation * expSo3(delta.segment<3>(0));
    x_.position += delta.segment<3>(3);
    x_.velocity += delta.segment<3>(6);
    x_.gyroBias += delta.segment<3>(9);
    x_.accelBias += delta.segment<3>(12);
    x_.gravity += delta.segment<3>(15);

    P_ = solver.solve(StateCov::Identity());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(hwh.bottomRightCorner<3, 3>());
    const Eigen::Vector3d lambda = eig.eigenvalues();
    result.positionConditioning = lambda(2) > 0 ? lambda(0) / lambda(2) : 0;
    result.weakestDirection = eig.eigenvectors().col(0);
    return delta.head<6>().norm();
}

}  // namespace livgm::mapping
