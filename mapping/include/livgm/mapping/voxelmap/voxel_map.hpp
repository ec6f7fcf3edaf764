// SPDX-License-Identifier: MIT
// VoxelMap: a size-adaptive map of planes (after Yuan et al., RA-L 2022). Space is hashed into
// root voxels; a root whose points are not planar is split into an octree until its leaves are
// planar or the deepest level is reached. Each plane keeps its mean, normal, the covariance of
// both (from the uncertainty of its points) and its point count, so a scan point can be
// weighed against the plane by both uncertainties.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

namespace livgm::mapping {

// Hash of integer voxel coordinates (Teschner et al.'s large primes spread neighbouring voxels
// over the buckets). Unsigned arithmetic: the products wrap instead of overflowing.
struct VoxelKeyHash {
    size_t operator()(const Eigen::Vector3i& k) const {
        return static_cast<size_t>((static_cast<uint64_t>(k.x()) * 73856093u) ^
                                   (static_cast<uint64_t>(k.y()) * 19349663u) ^
                                   (static_cast<uint64_t>(k.z()) * 83492791u));
    }
};

// A point's own measurement noise, a symmetric 3x3 kept as its upper triangle in single
// precision: the map holds about two million points, and the full float matrix made each 36
// bytes larger instead of 24 (`bench/lio_speed.sh`: 411 MiB peak without the noise, 495 with
// the full matrix, 460 with this).
class PointNoise {
public:
    PointNoise() = default;
    PointNoise(const Eigen::Matrix3d& m)  // NOLINT: a covariance converts as it is
        : upper_{float(m(0, 0)), float(m(0, 1)), float(m(0, 2)), float(m(1, 1)), float(m(1, 2)),
                 float(m(2, 2))} {}
    // Adds this to a sum of matrices (the plane fit's mean noise).
    void addTo(Eigen::Matrix3d& sum) const {
        sum(0, 0) += upper_[0], sum(1, 1) += upper_[3], sum(2, 2) += upper_[5];
        sum(0, 1) += upper_[1], sum(1, 0) += upper_[1];
        sum(0, 2) += upper_[2], sum(2, 0) += upper_[2];
        sum(1, 2) += upper_[4], sum(2, 1) += upper_[4];
    }

private:
    std::array<float, 6> upper_{};  // xx xy xz yy yz zz
};

// A point in the world frame with its 3x3 covariance.
struct UncertainPoint {
    Eigen::Vector3d p;
    Eigen::Matrix3d cov;
    // The part of cov that is the point's own measurement noise (range and bearing), which
    // scatters each point independently of the others; the pose's share of cov moves a whole
    // scan together and does not. A plane fit takes the mean of it out of the points' scatter
    // (fitPlane). Zero where unknown.
    PointNoise noise{};
};

struct Plane {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();  // over (normal, mean)
    Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();                  // ascending
    double radius = 0;  // sqrt of the largest eigenvalue: how far the plane reaches
    int points = 0;
    int layer = 0;  // octree level: 0 is a root voxel
};

// How "is this a plane" is judged.
enum class PlanarityTest {
    SmallestEigenvalue,  // lambda_min below planeThreshold (m^2), as VoxelMap
    Eta,                 // the paper's eta = lambda_min / sqrt(sum lambda^2) below etaThreshold
};

struct VoxelMapConfig {
    double voxelSize = 0.5;      // root voxel edge, m
    int maxLayer = 2;            // levels below the root: leaves down to voxelSize / 4
    int minPointsToFit = 5;      // per node, before a first plane fit
    int refitEvery = 5;          // new points between refits
    int maxPointsPerPlane = 50;  // after this a plane is frozen: old planes stay cheap
    PlanarityTest planarity = PlanarityTest::SmallestEigenvalue;
    double planeThreshold = 0.0025;  // m^2: a layer thinner than about 5 cm
    double etaThreshold = 0.1;
    double sigmaGate = 3;  // residuals beyond this many sigma do not match
    // The local map: root voxels farther than this from the sensor are dropped (0: never).
    double localMapRadius = 60;
};

// A point matched to a plane: what the filter's update needs.
struct PlaneMatch {
    Eigen::Vector3d normal;
    Eigen::Vector3d mean;
    double residual = 0;  // signed distance of the point from the plane, m
    double variance = 0;  // of the residual: plane and point uncertainty together
};

class VoxelMap {
  public:
    explicit VoxelMap(VoxelMapConfig config);
    ~VoxelMap();
    VoxelMap(VoxelMap&&) noexcept;
    VoxelMap& operator=(VoxelMap&&) noexcept;

    void insert(const std::vector<UncertainPoint>& points);
    // The most likely plane for a world point, if one passes the gates.
    std::optional<PlaneMatch> match(const UncertainPoint& point) const;
    // Drops root voxels farther than localMapRadius from `center`; returns how many.
    size_t evictFarFrom(const Eigen::Vector3d& center);

    size_t rootCount() const;
    std::vector<Plane> planes() const;  // every plane of the map
    // For each point, the index in planes() of the plane of the deepest voxel holding it, or
    // -1 where no voxel holding it has a plane (or its root was evicted).
    std::vector<int> planeIdsAt(const std::vector<Eigen::Vector3f>& points) const;
    const VoxelMapConfig& config() const { return config_; }

  private:
    struct Node;
    Eigen::Vector3i keyOf(const Eigen::Vector3d& p) const;

    VoxelMapConfig config_;
    std::unordered_map<Eigen::Vector3i, std::unique_ptr<Node>, VoxelKeyHash> roots_;
};

// Covariance of a LiDAR point in its sensor frame, from range noise along the beam and bearing
// noise across it (VoxelMap's model; both are standard deviations, the bearing in degrees).
Eigen::Matrix3d lidarPointCovariance(const Eigen::Vector3d& point, double rangeSigmaM,
                                     double bearingSigmaDeg);

}  // namespace livgm::mapping
