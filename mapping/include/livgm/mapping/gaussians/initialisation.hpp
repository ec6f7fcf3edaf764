// SPDX-License-Identifier: MIT
// Where the Gaussian map starts (the paper's §III-A): one Gaussian per registered LiDAR point
// of the LIO (map/points.ply), shaped by the distribution of the points of its voxel plane and
// rescaled by the point density (Σ_i = α_i Σ_plane), so that it is flat along the plane's
// normal and overlaps its neighbours without holes. The baselines of the paper's ablation are
// here too: Gaussians at random in the scene's bounds, and sparse starts of a few thousand
// points: the vision-only one of structure from motion (vision_points.hpp) and a stand-in
// drawn from the LiDAR's points. Colours start grey (SH DC 0, which
// renders 0.5); the trainer colours them from the camera frames.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "livgm/mapping/gaussians/gaussian_cloud.hpp"
#include "livgm/mapping/voxelmap/plane_ply.hpp"

namespace livgm::mapping::gaussians {

using mapping::PlanePoints;  // what map/points.ply holds

struct InitOptions {
    int shDegree = 2;        // SH bands allocated (higher bands start at 0)
    double opacity = 0.1;    // as 3DGS starts from a point cloud
    // σ across the plane, in units of the mean point spacing: a little over half, so that
    // neighbouring Gaussians meet above 1/e of their peak and no hole opens between them.
    double overlap = 0.6;
    // Along the normal, at least this σ (metres): a zero thickness would not render.
    double minThicknessM = 0.002;
    // A point without a plane (an edge, clutter): isotropic, this σ (metres).
    double isolatedSigmaM = 0.05;
};

// One Gaussian per point; a plane with fewer than 3 points counts its points as isolated.
GaussianCloud gaussiansFromPlanePoints(const PlanePoints& input, const InitOptions& options = {});

// The paper's random baseline: `count` isotropic Gaussians uniformly in [lo, hi], σ from the
// volume each one gets.
GaussianCloud randomGaussians(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, size_t count,
                              uint64_t seed, const InitOptions& options = {});

// Isotropic Gaussians at the points of a sparse start (structure from motion's) in the points'
// colours (linear RGB 0..1, one per point), σ from the mean squared distance to each point's 3
// nearest neighbours, as 3D-GS starts from COLMAP's points.
GaussianCloud gaussiansAtPoints(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& colours,
                                const InitOptions& options = {});

// A sparse stand-in drawn from the LiDAR's points: `count` of the points drawn at random, each displaced by
// `noiseM` (σ, the triangulation error of an SfM point), isotropic, σ from the spacing `count`
// points would have over the surfaces the input covers (one input point per `inputCellM` cell,
// as livgm lio --points-cell keeps them).
GaussianCloud sparseGaussians(const PlanePoints& input, double inputCellM, size_t count,
                              double noiseM, uint64_t seed, const InitOptions& options = {});

}  // namespace livgm::mapping::gaussians
