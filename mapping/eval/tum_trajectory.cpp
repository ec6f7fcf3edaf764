// SPDX-License-Identifier: MIT
#include "livgm/mapping/eval/tum_trajectory.hpp"

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace livgm::mapping {

using core::Status;
using core::StatusCode;

namespace {
constexpr double kLargestTimeS = 4e9;
}  // namespace

core::Result<Trajectory> readTumTrajectory(const std::string& path) {
    std::ifstream in(path);
    if (!in) return Status(StatusCode::NotFound, "cannot open " + path);
    Trajectory trajectory;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream fields(line);
        double t, x, y, z, qx, qy, qz, qw;
        const auto where = path + ":" + std::to_string(number) + ": ";
        if (!(fields >> t >> x >> y >> z >> qx >> qy >> qz >> qw)) {
            return Status(StatusCode::InvalidInput,
                          where + "expected 't x y z qx qy qz qw' (TUM), got '" + line + "'");
        }
        const Eigen::Quaterniond q(qw, qx, qy, qz);
        if (!std::isfinite(t + x + y + z) || std::abs(q.norm() - 1) > 1e-3) {
            return Status(StatusCode::InvalidInput,
                          where +
                              "not a pose: the numbers are not finite or the quaternion is not "
                              "of unit length");
        }
        // Nanoseconds in 64 bits, with room for the differences between two stamps.
        if (std::abs(t) > kLargestTimeS) {
            return Status(StatusCode::InvalidInput,
                          where + "time " + std::to_string(t) +
                              " s is out of range: TUM times are seconds, within +-4e9 (since the epoch or the session start)");
        }
        StampedPose p;
        p.stampNs = std::llround(t * 1e9);
        p.pose.linear() = q.normalized().toRotationMatrix();
        p.pose.translation() = Eigen::Vector3d(x, y, z);
        if (!trajectory.empty() && p.stampNs <= trajectory.back().stampNs) {
            return Status(StatusCode::InvalidInput, where + "time does not increase");
        }
        trajectory.push_back(p);
    }
    if (trajectory.empty()) return Status(StatusCode::InvalidInput, path + ": no poses");
    return trajectory;
}

Status writeTumTrajectory(const std::string& path, const Trajectory& trajectory) {
    std::FILE* out = std::fopen(path.c_str(), "w");
    if (!out) return Status(StatusCode::IoError, "cannot create " + path);
    std::fprintf(out, "# t x y z qx qy qz qw (body -> world; s, m)\n");
    for (const auto& p : trajectory) {
        const Eigen::Quaterniond q(p.pose.linear());
        const Eigen::Vector3d t = p.pose.translation();
        std::fprintf(out, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.stampNs * 1e-9, t.x(),
                     t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
    }
    return std::fclose(out) == 0 ? Status::ok()
                                 : Status(StatusCode::IoError, "cannot write " + path);
}

std::optional<Eigen::Isometry3d> interpolatePose(const Trajectory& gt, int64_t t, int64_t maxGapNs) {
    const auto after = std::lower_bound(
        gt.begin(), gt.end(), t, [](const StampedPose& p, int64_t s) { return p.stampNs < s; });
    if (after == gt.end()) return std::nullopt;
    if (after->stampNs == t) return after->pose;
    if (after == gt.begin()) return std::nullopt;
    const auto& a = *(after - 1);
    const auto& b = *after;
    if (b.stampNs - a.stampNs > maxGapNs) return std::nullopt;
    const double s =
        static_cast<double>(t - a.stampNs) / static_cast<double>(b.stampNs - a.stampNs);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = (1 - s) * a.pose.translation() + s * b.pose.translation();
    pose.linear() = Eigen::Quaterniond(a.pose.linear())
                        .slerp(s, Eigen::Quaterniond(b.pose.linear()))
                        .toRotationMatrix();
    return pose;
}

}  // namespace livgm::mapping
