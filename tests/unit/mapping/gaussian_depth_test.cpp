// SPDX-License-Identifier: MIT
// The LiDAR's depth in training (lidar_depth.hpp, TrainOptions::depthWeight): a wall of one
// colour looks the same at any depth, so the photometric loss does not bring a wrongly placed
// start back (it wanders, here nearer still); the depth the LiDAR saw does, and the colour is
// learnt all the same.
#include <gtest/gtest.h>

#include <cmath>

#include "livgm/mapping/gaussians/initialisation.hpp"
#include "livgm/mapping/gaussians/lidar_depth.hpp"
#include "livgm/mapping/gaussians/rasterizer.hpp"
#include "livgm/mapping/gaussians/spherical_harmonics.hpp"
#include "livgm/mapping/gaussians/trainer.hpp"

#include "frames_along_x.hpp"

namespace livgm::mapping::gaussians {
namespace {

constexpr float kWallX = 3.0f;

// A wall of one colour at x = 3 m, wider than any frame shows, seen by three cameras at
// y = -0.3, 0, 0.3 looking along +x.
struct PlainWall {
    GaussianCloud truth;
    std::vector<Keyframe> frames;
};

PlainWall plainWall(core::WorkerPool& pool) {
    PlanePoints in;
    for (float y = -3; y <= 3; y += 0.1f)
        for (float z = -3; z <= 3; z += 0.1f)
            in.points.emplace_back(kWallX, y, z), in.planeIds.push_back(0);
    InitOptions options;
    options.opacity = 0.9;
    options.shDegree = 0;
    PlainWall w{gaussiansFromPlanePoints(in, options), {}};
    const Eigen::Vector3f colour(0.4f, 0.55f, 0.7f);
    for (size_t i = 0; i < w.truth.size(); ++i)
        for (int k = 0; k < 3; ++k) w.truth.shOf(i)[k] = float((colour(k) - 0.5) / kShC0);
    w.frames = testing::framesAlongX(w.truth, {64, 48, 40, 40, 32, 24}, pool);
    return w;
}

double meanRenderedDepth(const GaussianCloud& cloud, const Keyframe& frame,
                         core::WorkerPool& pool) {
    Rasterizer raster(pool);
    const auto& depth = raster.forward(cloud, frame.camera, frame.pose, {}).depth;
    double sum = 0;
    for (float d : depth) sum += d;
    return sum / double(depth.size());
}

TEST(LidarDepth, EachFrameGetsTheDepthOfTheSurfacesItSees) {
    core::WorkerPool pool(2);
    PlainWall w = plainWall(pool);
    EXPECT_DOUBLE_EQ(attachLidarDepth(w.frames, w.truth, pool), 1.0);  // the wall fills every frame
    for (const auto& f : w.frames) {
        ASSERT_EQ(f.depth.size(), size_t(f.camera.width) * f.camera.height);
        for (float d : f.depth)
            ASSERT_NEAR(d, kWallX, 0.05);  // optical z of a wall facing the camera
    }
    // Where no surface is, no depth: the frames turned away from the wall.
    for (auto& f : w.frames)
        f.pose.rotation = -f.pose.rotation.eval(), f.pose.rotation.row(1) *= -1;
    EXPECT_DOUBLE_EQ(attachLidarDepth(w.frames, w.truth, pool), 0.0);
}

TEST(LidarDepth, MovesAWallToWhereTheLidarSawItWhichColourAloneCannot) {
    core::WorkerPool pool(2);
    PlainWall w = plainWall(pool);
    attachLidarDepth(w.frames, w.truth, pool);
    GaussianCloud start = w.truth;
    for (auto& x : start.mean[0]) x -= 0.1f;            // 10 cm too near
    std::fill(start.sh.begin(), start.sh.end(), 0.0f);  // and grey
    TrainOptions o;
    o.iterations = 200;
    o.densify.enabled = false;
    o.learnBackground = false;
    // The cameras span 0.6 m: 3DGS's position rate, scaled by that extent, is for rooms.
    o.positionLr = 1e-2;
    o.positionLrFinal = 1e-3;
    GaussianCloud colourOnly = start, withDepth = start;
    const std::vector<Keyframe> training{w.frames[0], w.frames[2]};
    trainGaussians(colourOnly, training, pool, o);
    o.depthWeight = 0.1;
    trainGaussians(withDepth, training, pool, o);
    const double before = meanRenderedDepth(start, w.frames[1], pool);
    const double colourDepth = meanRenderedDepth(colourOnly, w.frames[1], pool);
    const double lidarDepth = meanRenderedDepth(withDepth, w.frames[1], pool);
    const double startPsnr = framePsnr(start, w.frames, pool)[1];
    const double colourPsnr = framePsnr(colourOnly, w.frames, pool)[1],
                 depthPsnr = framePsnr(withDepth, w.frames, pool)[1];
    std::printf(
        "held-out depth %.3f m at the start; %.3f m trained on colour alone, %.3f m with the "
        "LiDAR's; PSNR %.1f dB at the start, %.1f and %.1f dB after\n",
        before, colourDepth, lidarDepth, startPsnr, colourPsnr, depthPsnr);
    EXPECT_NEAR(before, kWallX - 0.1, 0.01);
    EXPECT_GT(std::abs(colourDepth - kWallX), 0.05);  // colour says nothing of where the wall is
    EXPECT_NEAR(lidarDepth, kWallX, 0.02);
    EXPECT_GT(depthPsnr, startPsnr + 15);  // and the colour is learnt too
    EXPECT_GT(depthPsnr, 35);
}

}  // namespace
}  // namespace livgm::mapping::gaussians
