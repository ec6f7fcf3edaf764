// SPDX-License-Identifier: MIT
// Case I's vision-only start (issue 12, point 1): points triangulated from camera frames alone
// lie on the surfaces the frames show, carry the colour seen there, appear only where there is
// texture and parallax, and do not depend on the thread count.
#include "livgm/mapping/gaussians/vision_points.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "livgm/core/worker_pool.hpp"
#include "livgm/mapping/gaussians/initialisation.hpp"

namespace livgm::mapping::gaussians {
namespace {

// A wall at x = 4 m and, in front of it, a box face at x = 2.5 m; world z up. The wall is
// textured but for the band y > 1 m, which is one flat grey: no camera can place it.
constexpr double kWallX = 4, kBoxX = 2.5, kBlankFromY = 1;

// Smooth value noise in [0, 1] on surface coordinates, in blobs of `cellM`: what corners are
// found in. A hash of the lattice cell, interpolated bilinearly.
double noise(double a, double b, double cellM) {
    const auto hash = [](int64_t i, int64_t j) {
        uint64_t h = uint64_t(i) * 0x9E3779B97F4A7C15ull ^ uint64_t(j) * 0xC2B2AE3D27D4EB4Full;
        h ^= h >> 31, h *= 0xBF58476D1CE4E5B9ull, h ^= h >> 29;
        return double(h >> 11) / double(1ull << 53);
    };
    const double x = a / cellM, y = b / cellM;
    const int64_t i = int64_t(std::floor(x)), j = int64_t(std::floor(y));
    const double fx = x - double(i), fy = y - double(j);
    const double top = hash(i, j) + fx * (hash(i + 1, j) - hash(i, j));
    const double bottom = hash(i, j + 1) + fx * (hash(i + 1, j + 1) - hash(i, j + 1));
    return top + fy * (bottom - top);
}

struct Hit {
    double depthX;  // the x of the surface met
    Eigen::Vector3d rgb;
};

Hit castRay(const Eigen::Vector3d& from, const Eigen::Vector3d& dir) {
    const double tBox = (kBoxX - from.x()) / dir.x();
    const Eigen::Vector3d onBox = from + tBox * dir;
    if (std::abs(onBox.y()) < 0.5 && std::abs(onBox.z()) < 0.5) {
        // Blobs as large in the image as the wall's: the corners of both are as strong.
        const double n = noise(onBox.y() + 10, onBox.z(), 0.04 * kBoxX / kWallX);
        return {kBoxX, Eigen::Vector3d(0.8 * n + 0.1, 0.5 * n + 0.2, 0.3)};
    }
    const Eigen::Vector3d onWall = from + (kWallX - from.x()) / dir.x() * dir;
    if (onWall.y() > kBlankFromY) return {kWallX, Eigen::Vector3d::Constant(0.5)};
    const double n = noise(onWall.y(), onWall.z(), 0.04);
    return {kWallX, Eigen::Vector3d(0.3, 0.6 * n + 0.2, 0.9 * n)};
}

// A 320 × 256 frame of a camera at `centre` looking along +x, rendered with 2 × 2 samples a
// pixel (a real sensor integrates over its pixels).
Keyframe frameAt(const Eigen::Vector3d& centre) {
    Keyframe k;
    k.camera = {320, 256, 200, 200, 160, 128};
    Eigen::Matrix3f r;  // optical x right (-y), y down (-z), z forward (+x)
    r << 0, -1, 0, 0, 0, -1, 1, 0, 0;
    k.pose.rotation = r;
    k.pose.translation = -r * centre.cast<float>();
    const size_t plane = 320 * 256;
    k.rgb.assign(3 * plane, 0);
    for (int v = 0; v < 256; ++v)
        for (int u = 0; u < 320; ++u) {
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();
            for (const double su : {0.25, 0.75})
                for (const double sv : {0.25, 0.75}) {
                    const Eigen::Vector3d optical((u + su - 160) / 200, (v + sv - 128) / 200, 1);
                    sum += castRay(centre, r.transpose().cast<double>() * optical).rgb;
                }
            for (int c = 0; c < 3; ++c)
                k.rgb[c * plane + size_t(v) * 320 + size_t(u)] = float(sum(c) / 4);
        }
    return k;
}

// A sideways walk past the box: 12 frames 5 cm apart.
std::vector<Keyframe> sidewaysWalk(double stepM) {
    std::vector<Keyframe> frames;
    for (int i = 0; i < 12; ++i) frames.push_back(frameAt({0, -0.3 + stepM * i, 0.1}));
    return frames;
}

// The surface the walk sees at p: the first along the ray from near the walk through p.
Hit surfaceAt(const Eigen::Vector3f& p) {
    const Eigen::Vector3d from(0, p.y() * 0.1, p.z() * 0.1);
    return castRay(from, (p.cast<double>() - from).normalized());
}

TEST(VisionPoints, LieOnTheTexturedSurfacesWithTheirColour) {
    core::WorkerPool pool(2);
    VisionPointsStats stats;
    const auto frames = sidewaysWalk(0.05);
    VisionPointsOptions o;
    o.cornersPerFrame = 1000;  // all there are: the strongest 200 would all be on the wall
    const VisionPoints found = visionPoints(frames, o, pool, &stats);
    ASSERT_EQ(found.positions.size(), found.colours.size());
    std::printf("%zu reference frames, %zu corners, %zu matched, %zu triangulated\n",
                stats.referenceFrames, stats.corners, stats.matched, stats.triangulated);
    ASSERT_GE(found.positions.size(), 300u);
    std::vector<double> error;
    size_t onBlank = 0, onBox = 0, wrongColour = 0;
    for (size_t i = 0; i < found.positions.size(); ++i) {
        const Eigen::Vector3f& p = found.positions[i];
        const Hit truth = surfaceAt(p);
        error.push_back(std::abs(double(p.x()) - truth.depthX));
        // Corners at the band's edge see texture beside it; none lies well inside.
        if (p.y() > kBlankFromY + 0.1 && std::abs(p.x() - kWallX) < 0.5) ++onBlank;
        if (std::abs(p.x() - kBoxX) < 0.1) ++onBox;
        if ((truth.rgb - found.colours[i].cast<double>()).norm() > 0.25) ++wrongColour;
    }
    std::sort(error.begin(), error.end());
    const double median = error[error.size() / 2], p90 = error[error.size() * 9 / 10];
    std::printf(
        "%zu points: depth error median %.1f mm, 90th percentile %.1f mm; %zu on the box, %zu on "
        "the "
        "blank band, %zu of another colour\n",
        found.positions.size(), median * 1e3, p90 * 1e3, onBox, onBlank, wrongColour);
    // A match is good to about a fifth of a pixel: at 4 m with 0.1-0.25 m of baseline and f = 200
    // px, some 6 mm to 15 mm of depth.
    EXPECT_LT(median, 0.015);
    EXPECT_LT(p90, 0.05);
    EXPECT_GT(onBox, 30u) << "the nearer surface is found too";
    EXPECT_EQ(onBlank, 0u) << "a flat colour gives no corner and no match";
    EXPECT_LT(wrongColour, found.positions.size() / 20);
}

TEST(VisionPoints, NeedParallax) {
    core::WorkerPool pool(1);
    // Frames 1 mm apart never reach the baseline a match needs.
    EXPECT_TRUE(visionPoints(sidewaysWalk(0.001), {}, pool).positions.empty());
}

TEST(VisionPoints, AreTheSameOnAnyThreadCountAndKeepTheCap) {
    const auto frames = sidewaysWalk(0.05);
    core::WorkerPool one(1), two(2);
    VisionPointsOptions o;
    o.maxPoints = 150;
    const auto a = visionPoints(frames, o, one), b = visionPoints(frames, o, two);
    ASSERT_EQ(a.positions.size(), 150u);
    ASSERT_EQ(b.positions.size(), 150u);
    for (size_t i = 0; i < a.positions.size(); ++i) EXPECT_EQ(a.positions[i], b.positions[i]) << i;
}

TEST(VisionPoints, BecomeGaussiansSizedByTheirNeighbours) {
    // Four points on a 10 cm square and one far off: the square's Gaussians are as wide as their
    // neighbours are near, the lone one as wide as its distance to them.
    const std::vector<Eigen::Vector3f> points = {
        {0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}, {0.1f, 0.1f, 0}, {3, 0, 0}};
    const std::vector<Eigen::Vector3f> colours(points.size(), Eigen::Vector3f(0.9f, 0.5f, 0.1f));
    const GaussianCloud cloud = gaussiansAtPoints(points, colours);
    ASSERT_EQ(cloud.size(), 5u);
    const double square = std::sqrt((0.01 + 0.01 + 0.02) / 3);  // two sides and a diagonal
    EXPECT_NEAR(std::exp(cloud.logScale[0][0]), square, 1e-5);
    EXPECT_NEAR(std::exp(cloud.logScale[2][0]), square, 1e-5);
    EXPECT_GT(std::exp(cloud.logScale[0][4]), 2.8);
    // The colour renders as given: 0.5 + C0 · DC.
    EXPECT_NEAR(0.5 + 0.28209479177387814 * cloud.shOf(0)[0], 0.9, 1e-5);
    EXPECT_NEAR(0.5 + 0.28209479177387814 * cloud.shOf(0)[2], 0.1, 1e-5);
}

}  // namespace
}  // namespace livgm::mapping::gaussians
