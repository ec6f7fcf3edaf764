// SPDX-License-Identifier: MIT
#include "livgm/mapping/gaussians/colour_init.hpp"

#include <Eigen/Core>
#include <cmath>
#include <unordered_map>

#include "livgm/mapping/gaussians/lidar_depth.hpp"
#include "livgm/mapping/gaussians/rasterizer.hpp"
#include "livgm/mapping/gaussians/spherical_harmonics.hpp"
#include "livgm/mapping/voxelmap/voxel_map.hpp"  // VoxelKeyHash

namespace livgm::mapping::gaussians {
namespace {

// Bilinear sample of one plane at continuous pixel coordinates (centres at +0.5).
float sample(const float* plane, int width, int height, double u, double v) {
    const double x = std::clamp(u - 0.5, 0.0, width - 1.0), y = std::clamp(v - 0.5, 0.0, height - 1.0);
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
    const double fx = x - x0, fy = y - y0;
    const auto at = [&](int c, int r) { return double(plane[size_t(r) * width + c]); };
    return static_cast<float>((1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) +
                              fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1)));
}

// What no frame saw (a surface round a corner of the walk, the part of a wall that another hides
// in every frame) takes the mean colour of the seen Gaussians within `radiusM`, so that a view off
// the walk shows it as its surroundings rather than grey; with none that near it stays grey.
// Returns how many were coloured so.
size_t colourUnseenFromNeighbours(GaussianCloud& cloud, const std::vector<int>& seen, double radiusM) {
    if (radiusM <= 0) return 0;
    const auto cellOf = [&](size_t i) {
        return Eigen::Vector3i(int(std::floor(cloud.mean[0][i] / radiusM)), int(std::floor(cloud.mean[1][i] / radiusM)),
                               int(std::floor(cloud.mean[2][i] / radiusM)));
    };
    std::unordered_map<Eigen::Vector3i, std::vector<size_t>, VoxelKeyHash> grid;
    for (size_t i = 0; i < cloud.size(); ++i)
        if (seen[i]) grid[cellOf(i)].push_back(i);
    std::vector<std::pair<size_t, Eigen::Vector3f>> filled;
    for (size_t i = 0; i < cloud.size(); ++i) {
        if (seen[i]) continue;
        const Eigen::Vector3f p(cloud.mean[0][i], cloud.mean[1][i], cloud.mean[2][i]);
        Eigen::Vector3f dc = Eigen::Vector3f::Zero();
        int count = 0;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto cell = grid.find(cellOf(i) + Eigen::Vector3i(dx, dy, dz));
                    if (cell == grid.end()) continue;
                    for (const size_t j : cell->second) {
                        const Eigen::Vector3f q(cloud.mean[0][j], cloud.mean[1][j], cloud.mean[2][j]);
                        if ((q - p).squaredNorm() > radiusM * radiusM) continue;
                        dc += Eigen::Map<const Eigen::Vector3f>(cloud.shOf(j)), ++count;
                    }
                }
        if (count > 0) filled.emplace_back(i, dc / float(count));
    }
    // Written after the search, so that a filled Gaussian never colours another.
    for (const auto& [i, dc] : filled) Eigen::Map<Eigen::Vector3f>(cloud.shOf(i)) = dc;
    return filled.size();
}

}  // namespace

ColourInitStats colourFromKeyframes(GaussianCloud& cloud, const std::vector<Keyframe>& frames,
                                    core::WorkerPool& pool, double toleranceM, double neighbourRadiusM) {
    // The surfaces as the map has them: every Gaussian nearly opaque, for the depth only.
    const GaussianCloud opaque = opaqueSurfaces(cloud);
    Rasterizer raster(pool);
    const size_t n = cloud.size();
    std::vector<double> sum(3 * n, 0.0);
    std::vector<int> seen(n, 0);
    for (const Keyframe& f : frames) {
        const auto& depth = raster.forward(opaque, f.camera, f.pose, {}).medianDepth;
        const int w = f.camera.width, h = f.camera.height;
        const size_t plane = size_t(w) * h;
        for (size_t i = 0; i < n; ++i) {
            const Eigen::Vector3f p(cloud.mean[0][i], cloud.mean[1][i], cloud.mean[2][i]);
            const Eigen::Vector3f c = f.pose.rotation * p + f.pose.translation;
            if (c.z() < 0.2f) continue;
            const double u = f.camera.fx * c.x() / c.z() + f.camera.cx;
            const double v = f.camera.fy * c.y() / c.z() + f.camera.cy;
            if (u < 0 || v < 0 || u >= w || v >= h) continue;
            const float d = depth[size_t(v) * w + size_t(u)];
            if (d <= 0 || std::abs(c.z() - d) > toleranceM + 0.02 * d) continue;  // hidden
            for (int k = 0; k < 3; ++k) sum[3 * i + k] += sample(f.rgb.data() + k * plane, w, h, u, v);
            ++seen[i];
        }
    }
    ColourInitStats stats;
    for (size_t i = 0; i < n; ++i) {
        if (!seen[i]) continue;
        ++stats.coloured;
        float* sh = cloud.shOf(i);  // DC first, channel fastest; rendered colour = 0.5 + C0·DC
        for (int k = 0; k < 3; ++k)
            sh[k] = static_cast<float>((sum[3 * i + k] / seen[i] - 0.5) / kShC0);
    }
    stats.fromNeighbours = colourUnseenFromNeighbours(cloud, seen, neighbourRadiusM);
    stats.unseen = n - stats.coloured - stats.fromNeighbours;
    return stats;
}

}  // namespace livgm::mapping::gaussians
