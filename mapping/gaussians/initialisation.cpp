// SPDX-License-Identifier: MIT
#include "livgm/mapping/gaussians/initialisation.hpp"

#include "livgm/mapping/gaussians/spherical_harmonics.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <unordered_map>

namespace livgm::mapping::gaussians {
namespace {

float logit(double p) { return static_cast<float>(std::log(p / (1 - p))); }

// Appends a Gaussian: centre, axis scales (σ, metres) and rotation whose columns are the axes.
void append(GaussianCloud& cloud, const Eigen::Vector3f& centre, const Eigen::Vector3d& sigma,
            const Eigen::Matrix3d& axes, const InitOptions& options) {
    const size_t i = cloud.size();
    cloud.resize(i + 1);
    const Eigen::Quaterniond q(axes);
    for (int k = 0; k < 3; ++k) {
        cloud.mean[k][i] = centre(k);
        cloud.logScale[k][i] = static_cast<float>(std::log(sigma(k)));
    }
    cloud.rotation[0][i] = static_cast<float>(q.w());
    cloud.rotation[1][i] = static_cast<float>(q.x());
    cloud.rotation[2][i] = static_cast<float>(q.y());
    cloud.rotation[3][i] = static_cast<float>(q.z());
    cloud.opacityLogit[i] = logit(options.opacity);
    std::fill_n(cloud.shOf(i), 3 * cloud.coefficients(), 0.0f);  // grey until coloured
}

GaussianCloud emptyCloud(const InitOptions& options) {
    GaussianCloud cloud;
    cloud.shDegree = options.shDegree;
    return cloud;
}

}  // namespace

GaussianCloud gaussiansFromPlanePoints(const PlanePoints& input, const InitOptions& options) {
    // Σ_plane and the point count of each plane, from the points that name it.
    struct Moments {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
        size_t n = 0;
    };
    std::unordered_map<int, Moments> moments;
    for (size_t i = 0; i < input.points.size(); ++i) {
        if (input.planeIds[i] < 0) continue;
        auto& m = moments[input.planeIds[i]];
        const Eigen::Vector3d p = input.points[i].cast<double>();
        m.sum += p, m.outer += p * p.transpose(), ++m.n;
    }
    struct Shape {
        Eigen::Vector3d sigma;
        Eigen::Matrix3d axes;
    };
    std::unordered_map<int, Shape> shapes;
    for (const auto& [id, m] : moments) {
        if (m.n < 3) continue;
        const Eigen::Vector3d mean = m.sum / double(m.n);
        const Eigen::Matrix3d cov = m.outer / double(m.n) - mean * mean.transpose();
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
        // α_i: N points spread over a patch whose spread is λ (per axis, a uniform patch of
        // side L has λ = L²/12) are L/√N apart; a σ of `overlap` spacings is
        // α = 12·overlap²/N of the plane's own covariance.
        const double alpha = 12 * options.overlap * options.overlap / double(m.n);
        const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0);  // ascending
        Shape s;
        // Axes: largest spread first, the normal (smallest) last, right-handed.
        s.axes.col(0) = eig.eigenvectors().col(2);
        s.axes.col(1) = eig.eigenvectors().col(1);
        s.axes.col(2) = s.axes.col(0).cross(s.axes.col(1));
        s.sigma = Eigen::Vector3d(std::sqrt(alpha * lambda(2)), std::sqrt(alpha * lambda(1)),
                                  std::max(std::sqrt(alpha * lambda(0)), options.minThicknessM));
        // A plane's sliver (all points on a line) must not give a needle: no axis thinner
        // than the thickness floor.
        s.sigma = s.sigma.cwiseMax(options.minThicknessM);
        shapes.emplace(id, s);
    }
    GaussianCloud cloud = emptyCloud(options);
    for (size_t i = 0; i < input.points.size(); ++i) {
        const auto it = shapes.find(input.planeIds[i]);
        if (it != shapes.end()) {
            append(cloud, input.points[i], it->second.sigma, it->second.axes, options);
        } else {
            append(cloud, input.points[i], Eigen::Vector3d::Constant(options.isolatedSigmaM),
                   Eigen::Matrix3d::Identity(), options);
        }
    }
    return cloud;
}

GaussianCloud randomGaussians(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, size_t count,
                              uint64_t seed, const InitOptions& options) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<float> u(0, 1);
    const Eigen::Vector3f extent = hi - lo;
    // Each Gaussian's share of the volume, as a cube: σ half its side.
    const double side = std::cbrt(double(extent.prod()) / double(std::max<size_t>(count, 1)));
    GaussianCloud cloud = emptyCloud(options);
    for (size_t i = 0; i < count; ++i) {
        const Eigen::Vector3f p(lo.x() + u(random) * extent.x(), lo.y() + u(random) * extent.y(),
                                lo.z() + u(random) * extent.z());
        append(cloud, p, Eigen::Vector3d::Constant(side / 2), Eigen::Matrix3d::Identity(),
               options);
    }
    return cloud;
}

GaussianCloud gaussiansAtPoints(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& colours,
                                const InitOptions& options) {
    GaussianCloud cloud = emptyCloud(options);
    for (size_t i = 0; i < points.size(); ++i) {
        // The three smallest squared distances; brute force: a sparse start has a few thousand.
        std::array<double, 3> nearest{1e30, 1e30, 1e30};
        for (size_t j = 0; j < points.size(); ++j) {
            if (j == i) continue;
            const double d2 = (points[i] - points[j]).squaredNorm();
            if (d2 < nearest[2]) nearest[2] = d2, std::sort(nearest.begin(), nearest.end());
        }
        const size_t found = std::min<size_t>(3, points.size() - 1);
        const double meanSquared = found == 0 ? options.isolatedSigmaM * options.isolatedSigmaM
                                              : std::accumulate(nearest.begin(), nearest.begin() + found, 0.0) / found;
        // Coincident points would make a zero σ, which does not render.
        const double sigma = std::max(std::sqrt(meanSquared), options.minThicknessM);
        append(cloud, points[i], Eigen::Vector3d::Constant(sigma), Eigen::Matrix3d::Identity(), options);
        for (int k = 0; k < 3; ++k) cloud.shOf(i)[k] = static_cast<float>(shDcFromColour(colours[i](k)));
    }
    return cloud;
}

GaussianCloud sparseGaussians(const PlanePoints& input, double inputCellM, size_t count,
                              double noiseM, uint64_t seed, const InitOptions& options) {
    GaussianCloud cloud = emptyCloud(options);
    if (input.points.empty() || count == 0) return cloud;
    std::mt19937_64 random(seed);
    std::vector<size_t> order(input.points.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), random);
    order.resize(std::min(count, order.size()));
    std::sort(order.begin(), order.end());  // the input's order: deterministic and local
    // The input is about one point per `inputCellM` cell of the surfaces, so they cover about
    // N·cell² of surface, over which `count` points are cell·√(N/count) apart.
    const double sigma = options.overlap * inputCellM *
                         std::sqrt(double(input.points.size()) / double(order.size()));
    std::normal_distribution<float> noise(0, static_cast<float>(noiseM));
    for (const size_t i : order) {
        const Eigen::Vector3f p =
            input.points[i] + Eigen::Vector3f(noise(random), noise(random), noise(random));
        append(cloud, p, Eigen::Vector3d::Constant(sigma), Eigen::Matrix3d::Identity(), options);
    }
    return cloud;
}

}  // namespace livgm::mapping::gaussians
