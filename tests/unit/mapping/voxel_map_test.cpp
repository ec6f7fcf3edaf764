#include "livgm/mapping/voxelmap/voxel_map.hpp"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace livgm::mapping {
namespace {

// Points on z = height over [x0, x0 + size) x [y0, y0 + size), 2 cm noise along z, as a LiDAR
// 5 m away would see them.
std::vector<UncertainPoint> floorPatch(double x0, double y0, double size, double height, int n,
                                       uint32_t seed) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> u(0, size);
    std::normal_distribution<double> noise(0, 0.02);
    std::vector<UncertainPoint> points;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d p(x0 + u(random), y0 + u(random), height + noise(random));
        points.push_back({p, lidarPointCovariance(Eigen::Vector3d(5, 0, 0), 0.02, 0.05)});
    }
    return points;
}

}  // namespace

TEST(VoxelMap, APatchOfFloorBecomesOnePlaneThatMatchesPointsNearIt) {
    VoxelMap map({});
    map.insert(floorPatch(0.02, 0.02, 0.46, 0.1, 60, 1));  // inside the root voxel [0, 0.5)^3
    const auto planes = map.planes();
    ASSERT_EQ(planes.size(), 1u);
    EXPECT_NEAR(std::abs(planes[0].normal.z()), 1.0, 0.01);
    EXPECT_NEAR(planes[0].mean.z(), 0.1, 0.01);
    EXPECT_EQ(planes[0].layer, 0);
    EXPECT_GT(planes[0].cov.trace(), 0);  // the plane knows its own uncertainty

    UncertainPoint above{{0.25, 0.25, 0.115}, Eigen::Matrix3d::Identity() * 1e-4};
    const auto m = map.match(above);
    ASSERT_TRUE(m.has_value());
    EXPECT_NEAR(std::abs(m->residual), 0.015, 0.01);
    EXPECT_GT(m->variance, 1e-4 * 0.99);  // at least the point's own variance
    // Far off the plane (many sigma) there is no match.
    EXPECT_FALSE(map.match({{0.25, 0.25, 0.45}, Eigen::Matrix3d::Identity() * 1e-4}).has_value());
}

// The floor is seen first and settles as a plane; the wall comes later and splits the voxel.
TEST(VoxelMap, AVoxelHoldingACornerIsSplitUntilItsLeavesArePlanes) {
    VoxelMap map({});
    auto floor = floorPatch(0.0, 0.0, 0.5, 0.05, 200, 2);
    // A wall at x = 0.4 inside the same voxel.
    std::mt19937 random(3);
    std::uniform_real_distribution<double> u(0, 0.5);
    for (int i = 0; i < 200; ++i) {
        floor.push_back(
            {{0.4, u(random), 0.1 + u(random) * 0.8}, Eigen::Matrix3d::Identity() * 4e-4});
    }
    map.insert(floor);
    const auto planes = map.planes();
    ASSERT_GE(planes.size(), 2u);
    bool horizontal = false, vertical = false;
    for (const auto& p : planes) {
        EXPECT_GE(p.layer, 1);  // none at the root: it is not planar
        horizontal |= std::abs(p.normal.z()) > 0.95;
        vertical |= std::abs(p.normal.x()) > 0.95;
    }
    EXPECT_TRUE(horizontal);
    EXPECT_TRUE(vertical);
}

TEST(VoxelMap, TheEtaTestIsAvailableBesideTheEigenvalueThreshold) {
    VoxelMapConfig strict;
    strict.planarity = PlanarityTest::Eta;
    strict.etaThreshold = 0.001;  // nothing real is that flat
    strict.maxLayer = 0;
    VoxelMap none(strict);
    none.insert(floorPatch(0.02, 0.02, 0.46, 0.1, 60, 4));
    EXPECT_TRUE(none.planes().empty());

    strict.etaThreshold = 0.2;
    VoxelMap one(strict);
    one.insert(floorPatch(0.02, 0.02, 0.46, 0.1, 60, 4));
    EXPECT_EQ(one.planes().size(), 1u);
}

TEST(VoxelMap, TheLocalMapDropsWhatIsFarBehind) {
    VoxelMapConfig config;
    config.localMapRadius = 10;
    VoxelMap map(config);
    map.insert(floorPatch(0, 0, 0.5, 0.1, 20, 5));
    map.insert(floorPatch(30, 0, 0.5, 0.1, 20, 6));
    EXPECT_EQ(map.rootCount(), 2u);
    EXPECT_EQ(map.evictFarFrom(Eigen::Vector3d(29, 0, 0)), 1u);
    EXPECT_EQ(map.rootCount(), 1u);
    EXPECT_FALSE(map.match({{0.25, 0.25, 0.1}, Eigen::Matrix3d::Identity() * 1e-4}).has_value());
}

TEST(VoxelMap, EachPointIsGivenTheIndexOfThePlaneHoldingIt) {
    // Two floor patches at different heights in two root voxels; points.ply refers to
    // voxel_planes.ply by these indices, so they must follow the order of planes().
    VoxelMap map({});
    map.insert(floorPatch(0.02, 0.02, 0.46, 0.1, 60, 1));
    map.insert(floorPatch(1.02, 0.02, 0.46, 0.3, 60, 2));
    const auto planes = map.planes();
    ASSERT_EQ(planes.size(), 2u);
    const auto ids = map.planeIdsAt({{0.2f, 0.2f, 0.1f}, {1.2f, 0.3f, 0.3f}, {5, 5, 5}});
    ASSERT_EQ(ids.size(), 3u);
    ASSERT_GE(ids[0], 0);
    ASSERT_GE(ids[1], 0);
    EXPECT_NEAR(planes[ids[0]].mean.z(), 0.1, 0.01);
    EXPECT_NEAR(planes[ids[1]].mean.z(), 0.3, 0.01);
    EXPECT_EQ(ids[2], -1);  // no voxel there
}

// A floor patch seen by beams 60 degrees off its normal, each point moved by noise drawn from
// its own covariance (2 cm along the beam): plain PCA leans the normal about 0.75 degrees towards
// the beam on this 0.4 m patch, and a rig that keeps seeing new surfaces from one side turned its map by that lean
// (voxel_map.cpp). With each point's noise given, the fit takes it out.
TEST(VoxelMap, APlaneSeenObliquelyKeepsItsNormalWhenThePointsSayHowNoisyTheyAre) {
    const Eigen::Vector3d beam(std::sin(M_PI / 3), 0, -std::cos(M_PI / 3));
    const Eigen::Matrix3d noise = lidarPointCovariance(5 * beam, 0.02, 0.05);
    const Eigen::Matrix3d draw = noise.llt().matrixL();
    std::mt19937 random(7);
    std::uniform_real_distribution<double> u(0.05, 0.45);
    std::normal_distribution<double> n01(0, 1);
    std::vector<UncertainPoint> told, untold;
    for (int i = 0; i < 16000; ++i) {
        const Eigen::Vector3d p = Eigen::Vector3d(u(random), u(random), 0.25) +
                                  draw * Eigen::Vector3d(n01(random), n01(random), n01(random));
        told.push_back({p, noise, noise});
        untold.push_back({p, noise});
    }
    VoxelMapConfig config;
    config.maxLayer = 0;               // the patch's root voxel is one plane
    config.maxPointsPerPlane = 20000;  // fitted to every point, so the lean stands out
    const auto tiltDeg = [&](const std::vector<UncertainPoint>& points) {
        VoxelMap map(config);
        map.insert(points);
        // (A few noisy points fall into the next voxels: the patch's plane is the big one.)
        const auto planes = map.planes();
        const auto patch = std::max_element(planes.begin(), planes.end(), [](auto& a, auto& b) {
            return a.points < b.points;
        });
        EXPECT_TRUE(patch != planes.end() && patch->points > 15900);
        return patch == planes.end() ? 90.0 : std::acos(std::abs(patch->normal.z())) * 180 / M_PI;
    };
    const double leaning = tiltDeg(untold), corrected = tiltDeg(told);
    // Over seeds 7-12: 0.65-0.87 degrees without the noise (0.75 expected of plain PCA over a
    // 0.4 m patch), 0.02-0.19 with it.
    EXPECT_GT(leaning, 0.5);
    EXPECT_LT(corrected, 0.25);
}

TEST(LidarPointCovariance, RangeNoiseAlongTheBeamBearingNoiseAcrossIt) {
    const Eigen::Vector3d p(10, 0, 0);
    const Eigen::Matrix3d cov = lidarPointCovariance(p, 0.02, 0.1);
    EXPECT_NEAR(cov(0, 0), 0.02 * 0.02, 1e-9);
    const double across = 10 * std::sin(0.1 * M_PI / 180);
    EXPECT_NEAR(cov(1, 1), across * across, 1e-9);
    EXPECT_NEAR(cov(2, 2), across * across, 1e-9);
}

}  // namespace livgm::mapping
