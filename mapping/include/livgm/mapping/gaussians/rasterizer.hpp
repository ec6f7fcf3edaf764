// SPDX-License-Identifier: MIT
// The differentiable Gaussian rasterizer on the CPU (3DGS, EWA splatting):
//  forward:  project every Gaussian (local-affine Jacobian with a guard band, 0.3 px low-pass),
//            bin into 16×16 tiles, sort each tile's list by depth, blend front to back with
//            early termination; colour from SH, a background, alpha and two depths per pixel;
//  backward: the gradient of any loss on colour, alpha and accumulated depth with respect to
//            every Gaussian parameter and the camera pose, plus the statistics densification
//            needs (screen-space positional gradient, visibility).
// The formulas and constants are in shared/notes/gaussian-splatting.md §1. Float for the rig,
// double for the finite-difference tests: both are instantiated.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "livgm/core/worker_pool.hpp"
#include "livgm/mapping/gaussians/camera.hpp"
#include "livgm/mapping/gaussians/gaussian_cloud.hpp"

namespace livgm::mapping::gaussians {

inline constexpr int kTileSize = 16;

namespace detail {
template <typename S>
struct Splats;
}

struct RenderSettings {
    // Where no Gaussian is: this colour when given, else the cloud's own background.
    std::optional<std::array<double, 3>> background;
    double nearPlaneM = 0.2;  // Gaussians whose centre is closer are culled (3DGS uses 0.2)
    double lowPassPx = 0.3;   // added to the 2D covariance's diagonal: every splat ≥ ~1 px
    int shDegree = -1;        // active SH degree (the trainer's schedule); -1: the cloud's
};

// Planar images (one plane after another), row-major, width × height per plane.
template <typename Scalar>
struct RenderedImage {
    int width = 0, height = 0;
    std::vector<Scalar> colour;       // 3 planes, linear RGB, not clamped to 1
    std::vector<Scalar> alpha;        // 1 − transmittance left after the last Gaussian
    std::vector<Scalar> depthSum;     // Σ z·α·T: what a depth loss differentiates
    std::vector<Scalar> depth;        // expected depth depthSum / alpha; 0 where alpha is 0
    std::vector<Scalar> medianDepth;  // z of the Gaussian where T falls to 0.5; 0 if never
};

struct RenderStats {
    size_t visible = 0;     // Gaussians that reach at least one tile
    size_t pairs = 0;       // (Gaussian, tile) pairs
    uint64_t overlaps = 0;  // Gaussian-pixel evaluations (the work, for speed figures)
};

// ∂L/∂(output) per pixel, planar like the outputs; alpha and depthSum may be null (no loss).
template <typename Scalar>
struct ImageGradients {
    const Scalar* colour = nullptr;  // 3 planes
    const Scalar* alpha = nullptr;
    const Scalar* depthSum = nullptr;
};

// What densification reads, summed over the views that were back-propagated.
template <typename Scalar>
struct DensifyStats {
    std::vector<Scalar> screenGradient;  // Σ over views of ‖∂L/∂mean2D‖ in NDC units (×W/2, H/2)
    std::vector<uint32_t> visibleViews;  // views in which the Gaussian reached a tile
    std::vector<Scalar> maxRadiusPx;     // largest screen radius seen
    void reset(size_t n) {
        screenGradient.assign(n, Scalar(0));
        visibleViews.assign(n, 0);
        maxRadiusPx.assign(n, Scalar(0));
    }
};

// One render at a time; buffers are kept between calls, so a steady stream of same-sized
// renders allocates nothing. backward() refers to the last forward()'s cloud, camera and pose,
// which must still be alive and unchanged.
template <typename Scalar>
class RasterizerT {
  public:
    using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
    explicit RasterizerT(core::WorkerPool& pool) : pool_(pool) {}

    const RenderedImage<Scalar>& forward(const GaussianCloudT<Scalar>& cloud,
                                         const PinholeCamera& camera,
                                         const CameraPoseT<Scalar>& pose,
                                         const RenderSettings& settings);

    // Writes ∂L/∂parameter into `gradients` (same shape as the cloud); the pose gradient, if
    // asked for, is ∂L/∂δ for the left perturbation of CameraPoseT::leftPerturbed.
    void backward(const ImageGradients<Scalar>& outputGradients, GaussianCloudT<Scalar>& gradients,
                  Vector6* poseGradient = nullptr, DensifyStats<Scalar>* densify = nullptr);

    const RenderStats& stats() const { return stats_; }

  private:
    void project();
    void binAndSort();
    void blendTiles();
    void blendTilesBackward(const ImageGradients<Scalar>& outputGradients);
    void gatherPairGradients();
    detail::Splats<Scalar> splatArrays() const;

    core::WorkerPool& pool_;
    const GaussianCloudT<Scalar>* cloud_ = nullptr;
    PinholeCamera camera_;
    CameraPoseT<Scalar> pose_;
    RenderSettings settings_;
    std::array<Scalar, 3> background_{};  // the background this render uses, for the kernels
    int shDegree_ = 0;
    int tilesX_ = 0, tilesY_ = 0;

    // Per Gaussian, from project(): screen mean, conic, opacity, colour, view depth, radius.
    std::vector<Scalar> u_, v_, conicA_, conicB_, conicC_, opacity_, red_, green_, blue_, z_;
    std::vector<int32_t> radius_;  // 0: not visible in this view
    // Per tile [tileStart_[t], tileStart_[t+1]) of gaussianOfPair_, front to back.
    std::vector<uint32_t> tileStart_, tileFill_;
    std::vector<uint64_t> sortKey_;
    std::vector<uint32_t> gaussianOfPair_;
    std::vector<uint64_t> overlapsOfTile_;
    // Per pixel, for the backward: transmittance left and how many list entries it blended.
    std::vector<Scalar> finalT_;
    std::vector<uint32_t> lastEntry_;
    // Backward: per-pair partial sums (deterministic whatever thread ran which tile), then per
    // Gaussian: ∂u ∂v ∂A ∂B ∂C ∂o ∂r ∂g ∂b ∂z.
    static constexpr int kPairGradients = 10;
    std::vector<Scalar> pairGradient_, gaussianGradient_;
    std::vector<Vector6> poseGradientOf_;

    RenderedImage<Scalar> image_;
    RenderStats stats_;
};

using Rasterizer = RasterizerT<float>;

}  // namespace livgm::mapping::gaussians
