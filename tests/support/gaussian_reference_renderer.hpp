// SPDX-License-Identifier: MIT
// A brute-force renderer of 3D Gaussians, written for the tests: every pixel blends every
// Gaussian in depth order, no tiles, no screen-space bounds, its own projection and SH in
// double. It follows the same definition (EWA with the guard band, 0.3 px dilation, the alpha
// cut-offs, the 1e-4 transmittance stop) so the tiled rasterizer must agree with it exactly.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "livgm/mapping/gaussians/camera.hpp"
#include "livgm/mapping/gaussians/gaussian_cloud.hpp"
#include "livgm/mapping/gaussians/rasterizer.hpp"

namespace livgm::testing {

struct ReferenceImage {
    int width = 0, height = 0;
    std::vector<double> colour, alpha, depthSum, medianDepth;  // planar
};

// Real SH in the 3DGS order, straight from the table (degree ≤ 3).
inline double referenceSh(int k, const Eigen::Vector3d& d) {
    const double x = d.x(), y = d.y(), z = d.z();
    switch (k) {
        case 0:
            return 0.28209479177387814;
        case 1:
            return -0.4886025119029199 * y;
        case 2:
            return 0.4886025119029199 * z;
        case 3:
            return -0.4886025119029199 * x;
        case 4:
            return 1.0925484305920792 * x * y;
        case 5:
            return -1.0925484305920792 * y * z;
        case 6:
            return 0.31539156525252005 * (2 * z * z - x * x - y * y);
        case 7:
            return -1.0925484305920792 * x * z;
        case 8:
            return 0.5462742152960396 * (x * x - y * y);
        case 9:
            return -0.5900435899266435 * y * (3 * x * x - y * y);
        case 10:
            return 2.890611442640554 * x * y * z;
        case 11:
            return -0.4570457994644658 * y * (4 * z * z - x * x - y * y);
        case 12:
            return 0.3731763325901154 * z * (2 * z * z - 3 * x * x - 3 * y * y);
        case 13:
            return -0.4570457994644658 * x * (4 * z * z - x * x - y * y);
        case 14:
            return 1.445305721320277 * z * (x * x - y * y);
        default:
            return -0.5900435899266435 * x * (x * x - 3 * y * y);
    }
}

inline ReferenceImage renderReference(const mapping::gaussians::GaussianCloudT<double>& cloud,
                                      const mapping::gaussians::PinholeCamera& cam,
                                      const mapping::gaussians::CameraPoseT<double>& pose,
                                      const mapping::gaussians::RenderSettings& settings) {
    struct Splat {
        double depth, opacity;
        Eigen::Vector2d mean;
        Eigen::Matrix2d inverseCov;
        Eigen::Vector3d colour;
        size_t index;
    };
    std::vector<Splat> splats;
    const int degree =
        settings.shDegree < 0 ? cloud.shDegree : std::min(settings.shDegree, cloud.shDegree);
    const std::array<double, 3> background =
        settings.background ? *settings.background
                            : std::array<double, 3>{cloud.background[0], cloud.background[1], cloud.background[2]};
    const Eigen::Vector3d centre = -pose.rotation.transpose() * pose.translation;
    for (size_t i = 0; i < cloud.size(); ++i) {
        const Eigen::Vector3d mean(cloud.mean[0][i], cloud.mean[1][i], cloud.mean[2][i]);
        const Eigen::Vector3d t = pose.rotation * mean + pose.translation;
        if (t.z() < settings.nearPlaneM) continue;
        const Eigen::Quaterniond q(cloud.rotation[0][i], cloud.rotation[1][i], cloud.rotation[2][i],
                                   cloud.rotation[3][i]);
        const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
        const Eigen::Vector3d s(std::exp(cloud.logScale[0][i]), std::exp(cloud.logScale[1][i]),
                                std::exp(cloud.logScale[2][i]));
        const Eigen::Matrix3d cov = r * s.cwiseAbs2().asDiagonal() * r.transpose();
        const double tanX = 0.5 * cam.width / cam.fx, tanY = 0.5 * cam.height / cam.fy;
        const double sx = std::clamp(t.x() / t.z(), -cam.cx / cam.fx - 0.3 * tanX,
                                     (cam.width - cam.cx) / cam.fx + 0.3 * tanX);
        const double sy = std::clamp(t.y() / t.z(), -cam.cy / cam.fy - 0.3 * tanY,
                                     (cam.height - cam.cy) / cam.fy + 0.3 * tanY);
        Eigen::Matrix<double, 2, 3> j;
        j << cam.fx / t.z(), 0, -cam.fx * sx / t.z(), 0, cam.fy / t.z(), -cam.fy * sy / t.z();
        const Eigen::Matrix2d cov2 =
            j * pose.rotation * cov * pose.rotation.transpose() * j.transpose() +
            settings.lowPassPx * Eigen::Matrix2d::Identity();
        if (cov2.determinant() <= 0) continue;
        const Eigen::Vector3d dir = (mean - centre).normalized();
        Eigen::Vector3d colour;
        const int k = (degree + 1) * (degree + 1);
        for (int ch = 0; ch < 3; ++ch) {
            double sum = 0.5;
            for (int b = 0; b < k; ++b) sum += cloud.shOf(i)[3 * b + ch] * referenceSh(b, dir);
            colour[ch] = std::max(sum, 0.0);
        }
        splats.push_back({t.z(),
                          1 / (1 + std::exp(-cloud.opacityLogit[i])),
                          {cam.fx * t.x() / t.z() + cam.cx, cam.fy * t.y() / t.z() + cam.cy},
                          cov2.inverse(),
                          colour,
                          i});
    }
    std::sort(splats.begin(), splats.end(), [](const Splat& a, const Splat& b) {
        return a.depth != b.depth ? a.depth < b.depth : a.index < b.index;
    });
    ReferenceImage image;
    image.width = cam.width, image.height = cam.height;
    const size_t pixels = size_t(cam.width) * cam.height;
    image.colour.assign(3 * pixels, 0), image.alpha.assign(pixels, 0);
    image.depthSum.assign(pixels, 0), image.medianDepth.assign(pixels, 0);
    for (int y = 0; y < cam.height; ++y) {
        for (int x = 0; x < cam.width; ++x) {
            const size_t at = size_t(y) * cam.width + x;
            double transmittance = 1;
            Eigen::Vector3d colour = Eigen::Vector3d::Zero();
            for (const auto& s : splats) {
                const Eigen::Vector2d d = s.mean - Eigen::Vector2d(x + 0.5, y + 0.5);
                const double power = -0.5 * d.dot(s.inverseCov * d);
                if (power > 0) continue;
                const double a = std::min(0.99, s.opacity * std::exp(power));
                if (a < 1.0 / 255) continue;
                const double next = transmittance * (1 - a);
                if (next < 1e-4) break;
                colour += a * transmittance * s.colour;
                image.depthSum[at] += a * transmittance * s.depth;
                if (transmittance > 0.5 && next <= 0.5) image.medianDepth[at] = s.depth;
                transmittance = next;
            }
            for (int ch = 0; ch < 3; ++ch) {
                image.colour[ch * pixels + at] =
                    colour[ch] + transmittance * background[ch];
            }
            image.alpha[at] = 1 - transmittance;
        }
    }
    return image;
}

}  // namespace livgm::testing
