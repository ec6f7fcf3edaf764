// SPDX-License-Identifier: MIT
#include "analytic_world.hpp"

#include <cmath>
#include <limits>

namespace livgm::drivers::sim {
namespace {

constexpr double kGravity = 9.80665;
const Eigen::Vector3d kRoomMin(0, 0, 0), kRoomMax(8, 6, 3);

struct Box {
    Eigen::Vector3d min, max, tint;
};
struct Cylinder {  // vertical
    Eigen::Vector2d centre;
    double radius, zMin, zMax;
    Eigen::Vector3d tint;
};
struct Sphere {
    Eigen::Vector3d centre;
    double radius;
    Eigen::Vector3d tint;
};

// Furniture chosen so that the circle walk (radius 1.5 m about the room centre at 1.4 m
// height) passes clear of all of it.
const Box kBoxes[] = {
    {{2.0, 1.0, 0.0}, {3.2, 1.8, 0.75}, {0.8, 0.55, 0.3}},  // table
    {{6.5, 4.5, 0.0}, {7.6, 5.8, 2.0}, {0.35, 0.45, 0.7}},  // cabinet
};
const Cylinder kPillar{{5.5, 1.5}, 0.25, 0.0, 3.0, {0.75, 0.75, 0.7}};
const Sphere kBall{{1.5, 4.5, 1.0}, 0.4, {0.8, 0.25, 0.25}};

// A hash of two integers into [0, 1): repeatable centimetre-scale grain.
double grain(int64_t a, int64_t b) {
    uint64_t h = static_cast<uint64_t>(a) * 0x9E3779B97F4A7C15ull ^
                 static_cast<uint64_t>(b) * 0xC2B2AE3D27D4EB4Full;
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// Texture over surface coordinates (u, v) in metres: stripes, a checker and grain, so images
// have gradients at every scale a photometric optimiser looks at.
double texture(double u, double v) {
    const double waves = 0.2 * std::sin(2 * M_PI * u / 0.37) * std::cos(2 * M_PI * v / 0.29);
    const double checker =
        ((static_cast<int64_t>(std::floor(u / 0.25)) + static_cast<int64_t>(std::floor(v / 0.25))) &
         1)
            ? 0.12
            : -0.12;
    const double fine = 0.16 * (grain(static_cast<int64_t>(std::floor(u / 0.02)),
                                      static_cast<int64_t>(std::floor(v / 0.02))) -
                                0.5);
    return std::clamp(0.5 + waves + checker + fine, 0.05, 1.0);
}

SurfaceHit shade(double range, double u, double v, const Eigen::Vector3d& tint) {
    const double t = texture(u, v);
    return {range, tint * t, 0.2 + 0.6 * t};
}

// Surface coordinates for an axis-aligned face with normal along `axis`.
std::pair<double, double> faceCoordinates(const Eigen::Vector3d& p, int axis) {
    if (axis == 0) return {p.y(), p.z()};
    if (axis == 1) return {p.x(), p.z()};
    return {p.x(), p.y()};
}

// Slab test: the entry distance into a box from outside and the axis of the face hit.
std::optional<std::pair<double, int>> enterBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                               const Eigen::Vector3d& lo,
                                               const Eigen::Vector3d& hi) {
    double tNear = -std::numeric_limits<double>::infinity(),
           tFar = std::numeric_limits<double>::infinity();
    int axis = 0;
    for (int i = 0; i < 3; ++i) {
        if (std::abs(d[i]) < 1e-12) {
            if (o[i] < lo[i] || o[i] > hi[i]) return std::nullopt;
            continue;
        }
        double t0 = (lo[i] - o[i]) / d[i], t1 = (hi[i] - o[i]) / d[i];
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > tNear) tNear = t0, axis = i;
        tFar = std::min(tFar, t1);
    }
    if (tNear > tFar || tNear <= 1e-9) return std::nullopt;
    return std::make_pair(tNear, axis);
}

}  // namespace

Eigen::Isometry3d toIsometry(const core::Extrinsic& e) {
    const double r = e.rotationRpyDeg[0] * M_PI / 180, p = e.rotationRpyDeg[1] * M_PI / 180,
                 y = e.rotationRpyDeg[2] * M_PI / 180;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    t.translation() = Eigen::Vector3d(e.translation[0], e.translation[1], e.translation[2]);
    return t;
}

AnalyticWorld::AnalyticWorld(const core::WorldDescription& description, core::Stamp origin)
    : description_(description), origin_(origin) {}

RigPose AnalyticWorld::poseAtSeconds(double t) const {
    const Eigen::Vector3d centre(4.0, 3.0, 1.4);
    if (description_.trajectory == "still" || description_.speedMps == 0) {
        return {centre, Eigen::Matrix3d::Identity()};
    }
    // Walk a circle of radius 1.5 m; a person's gait adds ~1.8 Hz sway, bob, pitch and roll.
    const double radius = 1.5;
    const double omega = description_.speedMps / radius;
    const double a = omega * t;
    const double gait = 2 * M_PI * 1.8 * t;
    const Eigen::Vector3d lateral(std::cos(a), std::sin(a), 0);
    const Eigen::Vector3d position = centre + radius * lateral +
                                     0.02 * std::sin(gait / 2) * lateral +
                                     Eigen::Vector3d(0, 0, 0.015 * std::sin(gait));
    const double yaw = a + M_PI / 2 + 0.05 * std::sin(gait / 2);
    const double pitch = 0.04 * std::sin(gait + 0.3);
    const double roll = 0.03 * std::sin(gait / 2 + 0.7);
    const Eigen::Matrix3d orientation = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                            .toRotationMatrix();
    return {position, orientation};
}

RigPose AnalyticWorld::poseAt(core::Stamp stamp) const {
    return poseAtSeconds(core::toSeconds(stamp - origin_));
}

BodyMotion AnalyticWorld::motionAt(core::Stamp stamp) const {
    // Central differences of the closed-form pose; h = 1 ms keeps the error far below the
    // noise of any IMU model while staying clear of rounding.
    const double t = core::toSeconds(stamp - origin_);
    const double h = 1e-3;
    const RigPose before = poseAtSeconds(t - h), now = poseAtSeconds(t),
                  after = poseAtSeconds(t + h);
    const Eigen::Vector3d acceleration =
        (after.position - 2 * now.position + before.position) / (h * h);
    const Eigen::Matrix3d dR = before.orientation.transpose() * after.orientation;
    const Eigen::AngleAxisd delta(dR);
    BodyMotion motion;
    motion.angularVelocity =
        now.orientation.transpose() * before.orientation * (delta.axis() * delta.angle() / (2 * h));
    motion.specificForce =
        now.orientation.transpose() * (acceleration + Eigen::Vector3d(0, 0, kGravity));
    return motion;
}

std::optional<SurfaceHit> AnalyticWorld::raycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                                 double maxRange) const {
    std::optional<SurfaceHit> best;
    double bestRange = maxRange;
    const auto consider = [&](double range, auto&& makeHit) {
        if (range > 1e-6 && range < bestRange) bestRange = range, best = makeHit();
    };

    // Room walls, floor and ceiling, seen from inside: the nearest exit through a slab.
    for (int i = 0; i < 3; ++i) {
        if (std::abs(d[i]) < 1e-12) continue;
        const double range = ((d[i] > 0 ? kRoomMax[i] : kRoomMin[i]) - o[i]) / d[i];
        consider(range, [&] {
            const auto [u, v] = faceCoordinates(o + range * d, i);
            const Eigen::Vector3d tint = i == 2 ? (d[i] < 0 ? Eigen::Vector3d(0.6, 0.5, 0.4)
                                                            : Eigen::Vector3d(0.9, 0.9, 0.9))
                                                : Eigen::Vector3d(0.85, 0.8, 0.7);
            return shade(range, u, v, tint);
        });
    }
    for (const Box& box : kBoxes) {
        if (auto entry = enterBox(o, d, box.min, box.max)) {
            consider(entry->first, [&] {
                const auto [u, v] = faceCoordinates(o + entry->first * d, entry->second);
                return shade(entry->first, u, v, box.tint);
            });
        }
    }
    {  // pillar: solve |(o + t d)_xy - c|² = r² for the nearer root
        const Eigen::Vector2d oc = o.head<2>() - kPillar.centre, dxy = d.head<2>();
        const double a = dxy.squaredNorm(), b = 2 * oc.dot(dxy),
                     c = oc.squaredNorm() - kPillar.radius * kPillar.radius;
        const double disc = b * b - 4 * a * c;
        if (a > 1e-12 && disc >= 0) {
            const double range = (-b - std::sqrt(disc)) / (2 * a);
            const double z = o.z() + range * d.z();
            if (z >= kPillar.zMin && z <= kPillar.zMax) {
                consider(range, [&] {
                    const Eigen::Vector3d p = o + range * d;
                    const double angle =
                        std::atan2(p.y() - kPillar.centre.y(), p.x() - kPillar.centre.x());
                    return shade(range, angle * kPillar.radius, p.z(), kPillar.tint);
                });
            }
        }
    }
    {  // ball
        const Eigen::Vector3d oc = o - kBall.centre;
        const double b = oc.dot(d), c = oc.squaredNorm() - kBall.radius * kBall.radius;
        const double disc = b * b - c;
        if (disc >= 0) {
            const double range = -b - std::sqrt(disc);
            consider(range, [&] {
                const Eigen::Vector3d n = (o + range * d - kBall.centre) / kBall.radius;
                return shade(range, std::atan2(n.y(), n.x()) * kBall.radius,
                             std::asin(n.z()) * kBall.radius, kBall.tint);
            });
        }
    }
    return best;
}

}  // namespace livgm::drivers::sim
