// SPDX-License-Identifier: MIT
#include "livgm/mapping/voxelmap/voxel_map.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace livgm::mapping {

struct VoxelMap::Node {
    Eigen::Vector3d center;
    double halfSize;
    int layer;
    std::vector<UncertainPoint> points;
    std::optional<Plane> plane;
    bool split = false;
    bool frozen = false;  // no more updates: a settled plane, or a deep node that never was one
    std::vector<UncertainPoint> outliers;  // of a settled plane: points that do not fit it
    int sinceFit = 0;
    int total = 0;
    std::array<std::unique_ptr<Node>, 8> children;

    Node(Eigen::Vector3d c, double h, int l) : center(c), halfSize(h), layer(l) {}
};

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Fits a plane to the points; `planar` says whether it passes the configured test.
Plane fitPlane(const std::vector<UncertainPoint>& points, const VoxelMapConfig& config, int layer,
               bool& planar) {
    const double n = static_cast<double>(points.size());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero(), noise = Eigen::Matrix3d::Zero();
    for (const auto& p : points) {
        mean += p.p, second += p.p * p.p.transpose();
        p.noise.addTo(noise);
    }
    mean /= n;
    // The points' scatter is the surface's own spread plus their noise. A LiDAR's noise lies
    // along its beams, so on a surface seen obliquely it leans the scatter, and its smallest
    // eigenvector with it, towards the beam: with 2 cm of range noise about 0.5 degrees on a
    // 0.5 m patch seen at 60 degrees. A rig turning into new ground sees the new surfaces at
    // the edge of its view, always from the same side, and the lean came back as a turn of the
    // map against the gyro (a spurious gyro bias of about 0.0025 rad/s in the circle walk, in
    // proportion to the range noise, its sign the turn's): the yaw drifted 2-3 degrees a lap.
    // So the plane's axes come from the scatter without the noise. Its eigenvalues stay those
    // of the points as they are: the planarity test, the gates and the normal's uncertainty
    // below must allow for the noise, and were set with it (taking the noise out of them too
    // gave a worse LIO: courtyard mean 1.4 cm against 1.2, seeds 1-8).
    const Eigen::Matrix3d scatter = second / n - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(scatter - noise / n);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> asSeen(scatter, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d lambda = asSeen.eigenvalues().cwiseMax(0);  // ascending
    const Eigen::Matrix3d u = axes.eigenvectors();

    Plane plane;
    plane.mean = mean;
    plane.normal = u.col(0);
    plane.eigenvalues = lambda;
    plane.radius = std::sqrt(lambda(2));
    plane.points = static_cast<int>(points.size());
    plane.layer = layer;
    if (config.planarity == PlanarityTest::Eta) {
        planar = lambda(0) / std::max(1e-12, lambda.norm()) < config.etaThreshold;
    } else {
        planar = lambda(0) < config.planeThreshold;
    }
    if (!planar) return plane;

    // Covariance of (normal, mean) from each point's covariance, through the derivatives of
    // the eigenvector and the mean with respect to that point (VoxelMap eqs. 5-8).
    Matrix6d cov = Matrix6d::Zero();
    for (const auto& p : points) {
        Eigen::Matrix<double, 6, 3> j = Eigen::Matrix<double, 6, 3>::Zero();
        Eigen::Matrix3d f = Eigen::Matrix3d::Zero();
        for (int m = 1; m < 3; ++m) {
            if (lambda(0) == lambda(m)) continue;  // degenerate: no information
            f.row(m) = (p.p - mean).transpose() *
                       (u.col(m) * u.col(0).transpose() + u.col(0) * u.col(m).transpose()) /
                       (n * (lambda(0) - lambda(m)));
        }
        j.topRows<3>() = u * f;
        j.bottomRows<3>() = Eigen::Matrix3d::Identity() / n;
        cov += j * p.cov * j.transpose();
    }
    plane.cov = cov;
    return plane;
}

int childIndex(const Eigen::Vector3d& center, const Eigen::Vector3d& p) {
    return (p.x() > center.x() ? 1 : 0) | (p.y() > center.y() ? 2 : 0) |
           (p.z() > center.z() ? 4 : 0);
}

}  // namespace

VoxelMap::VoxelMap(VoxelMapConfig config) : config_(config) {}
VoxelMap::~VoxelMap() = default;
VoxelMap::VoxelMap(VoxelMap&&) noexcept = default;
VoxelMap& VoxelMap::operator=(VoxelMap&&) noexcept = default;

Eigen::Vector3i VoxelMap::keyOf(const Eigen::Vector3d& p) const {
    return (p / config_.voxelSize).array().floor().cast<int>();
}

namespace {

// Adds a point to a node, refitting, splitting or freezing it as its points call for.
template <typename Node>
void insertInto(Node& node, const UncertainPoint& point, const VoxelMapConfig& config) {
    if (node.split) {
        const int k = childIndex(node.center, point.p);
        auto& child = node.children[k];
        if (!child) {
            const double h = node.halfSize / 2;
            const Eigen::Vector3d offset((k & 1) ? h : -h, (k & 2) ? h : -h, (k & 4) ? h : -h);
            child = std::make_unique<Node>(node.center + offset, h, node.layer + 1);
        }
        insertInto(*child, point, config);
        return;
    }
    ++node.total;
    if (node.frozen) {
        if (!node.plane) return;
        // A settled plane ignores points on it, but a surface that appears later in the same
        // voxel (a wall behind a door that opened) must not be ignored for ever: enough points
        // off the plane wake the node up, and it is refit or split with them.
        const Plane& plane = *node.plane;
        const double distance = plane.normal.dot(point.p - plane.mean);
        const double sigma =
            std::sqrt(plane.eigenvalues(0) + plane.normal.dot(point.cov * plane.normal));
        if (std::abs(distance) <= config.sigmaGate * sigma) return;
        node.outliers.push_back(point);
        if (static_cast<int>(node.outliers.size()) < 2 * config.minPointsToFit) return;
        node.frozen = false;
        node.points.insert(node.points.end(), node.outliers.begin(), node.outliers.end());
        node.outliers = {};
        node.sinceFit = config.refitEvery - 1;
    } else {
        node.points.push_back(point);
    }
    ++node.sinceFit;
    const bool due = node.plane ? node.sinceFit >= config.refitEvery
                                : static_cast<int>(node.points.size()) >= config.minPointsToFit;
    if (!due) return;
    node.sinceFit = 0;
    bool planar = false;
    Plane fitted = fitPlane(node.points, config, node.layer, planar);
    if (planar) {
        node.plane = fitted;
        // Settled: keep the points it was fit to (a later split needs them), take no more.
        if (node.total >= config.maxPointsPerPlane) node.frozen = true;
        return;
    }
    node.plane.reset();
    if (node.layer < config.maxLayer) {
        node.split = true;
        auto points = std::move(node.points);
        node.points = {};
        for (const auto& p : points) insertInto(node, p, config);
    } else if (node.total >= 2 * config.maxPointsPerPlane) {
        node.frozen = true;  // clutter at the finest level: stop spending time on it
        node.points = {};
    }
}

// The best match among the planes of a node and its children.
template <typename Node>
void bestMatch(const Node& node, const UncertainPoint& point, const VoxelMapConfig& config,
               std::optional<PlaneMatch>& best, double& bestLikelihood) {
    if (node.split) {
        for (const auto& child : node.children) {
            if (child) bestMatch(*child, point, config, best, bestLikelihood);
        }
        return;
    }
    if (!node.plane) return;
    const Plane& plane = *node.plane;
    const Eigen::Vector3d offset = point.p - plane.mean;
    const double distance = plane.normal.dot(offset);
    // Beyond the plane's reach the plane says nothing about the point.
    const double along = offset.squaredNorm() - distance * distance;
    if (along > 9 * plane.radius * plane.radius) return;
    Eigen::Matrix<double, 1, 6> j;
    j << offset.transpose(), -plane.normal.transpose();
    const double variance =
        (j * plane.cov * j.transpose())(0) + plane.normal.dot(point.cov * plane.normal);
    const double sigma = std::sqrt(std::max(variance, 1e-12));
    if (std::abs(distance) > config.sigmaGate * sigma) return;
    const double likelihood = std::exp(-0.5 * distance * distance / (sigma * sigma)) / sigma;
    if (likelihood > bestLikelihood) {
        bestLikelihood = likelihood;
        best = PlaneMatch{plane.normal, plane.mean, distance, sigma * sigma};
    }
}

template <typename Node>
void collectPlanes(const Node& node, std::vector<Plane>& out) {
    if (node.plane) out.push_back(*node.plane);
    for (const auto& child : node.children) {
        if (child) collectPlanes(*child, out);
    }
}

// The same walk as collectPlanes: each node with a plane gets the index planes() gives it.
template <typename Node>
void numberPlanes(const Node& node, std::unordered_map<const Node*, int>& ids) {
    if (node.plane) ids.emplace(&node, static_cast<int>(ids.size()));
    for (const auto& child : node.children) {
        if (child) numberPlanes(*child, ids);
    }
}

}  // namespace

void VoxelMap::insert(const std::vector<UncertainPoint>& points) {
    for (const auto& point : points) {
        const Eigen::Vector3i key = keyOf(point.p);
        auto& root = roots_[key];
        if (!root) {
            const Eigen::Vector3d center = (key.cast<double>().array() + 0.5) * config_.voxelSize;
            root = std::make_unique<Node>(center, config_.voxelSize / 2, 0);
        }
        insertInto(*root, point, config_);
    }
}

std::optional<PlaneMatch> VoxelMap::match(const UncertainPoint& point) const {
    std::optional<PlaneMatch> best;
    double likelihood = 0;
    const Eigen::Vector3i key = keyOf(point.p);
    if (const auto it = roots_.find(key); it != roots_.end()) {
        bestMatch(*it->second, point, config_, best, likelihood);
        if (best) return best;
    }
    // Near a face of its voxel a point may belong to the plane next door: try the one
    // neighbour on the side it is closest to.
    const Eigen::Vector3d center = (key.cast<double>().array() + 0.5) * config_.voxelSize;
    const Eigen::Vector3d rel = (point.p - center) / config_.voxelSize;  // -0.5 .. 0.5
    Eigen::Index axis = 0;
    rel.cwiseAbs().maxCoeff(&axis);
    if (std::abs(rel(axis)) < 0.25) return best;
    Eigen::Vector3i neighbour = key;
    neighbour(axis) += rel(axis) > 0 ? 1 : -1;
    if (const auto it = roots_.find(neighbour); it != roots_.end()) {
        bestMatch(*it->second, point, config_, best, likelihood);
    }
    return best;
}

size_t VoxelMap::evictFarFrom(const Eigen::Vector3d& center) {
    if (config_.localMapRadius <= 0) return 0;
    const double r2 = config_.localMapRadius * config_.localMapRadius;
    size_t evicted = 0;
    for (auto it = roots_.begin(); it != roots_.end();) {
        if ((it->second->center - center).squaredNorm() > r2) {
            it = roots_.erase(it), ++evicted;
        } else {
            ++it;
        }
    }
    return evicted;
}

size_t VoxelMap::rootCount() const { return roots_.size(); }

std::vector<int> VoxelMap::planeIdsAt(const std::vector<Eigen::Vector3f>& points) const {
    std::unordered_map<const Node*, int> ids;
    for (const auto& [key, root] : roots_) numberPlanes(*root, ids);
    std::vector<int> out;
    out.reserve(points.size());
    for (const auto& point : points) {
        const Eigen::Vector3d p = point.cast<double>();
        int id = -1;
        const auto it = roots_.find(keyOf(p));
        for (const Node* node = it == roots_.end() ? nullptr : it->second.get(); node;
             node = node->children[childIndex(node->center, p)].get()) {
            if (node->plane) id = ids.at(node);
        }
        out.push_back(id);
    }
    return out;
}

std::vector<Plane> VoxelMap::planes() const {
    std::vector<Plane> out;
    for (const auto& [key, root] : roots_) collectPlanes(*root, out);
    return out;
}

Eigen::Matrix3d lidarPointCovariance(const Eigen::Vector3d& point, double rangeSigmaM,
                                     double bearingSigmaDeg) {
    const double range = std::max(point.norm(), 1e-3);
    const Eigen::Vector3d beam = point / range;
    // Two directions across the beam.
    const Eigen::Vector3d helper =
        std::abs(beam.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    Eigen::Matrix<double, 3, 2> across;
    across.col(0) = beam.cross(helper).normalized();
    across.col(1) = beam.cross(across.col(0));
    const double s = std::sin(bearingSigmaDeg * M_PI / 180);
    const Eigen::Matrix<double, 3, 2> a = range * across;
    return rangeSigmaM * rangeSigmaM * beam * beam.transpose() + s * s * a * a.transpose();
}

}  // namespace livgm::mapping
