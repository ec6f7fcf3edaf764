// SPDX-License-Identifier: MIT
#include "livgm/mapping/gaussians/rasterizer.hpp"

#include <algorithm>
#include <cstring>

#include "projection.hpp"
#include "tile_blend.hpp"

namespace livgm::mapping::gaussians {

namespace {

// The tile kernels for this machine: on x86 with AVX2 and FMA the same code compiled for
// 8-wide vectors (2.3x the forward here), else the baseline (SSE2 on x86-64, NEON on arm64).
// Sums over a tile's pixels then add in another order, so float gradients differ in the last
// bits between the two; each is deterministic.
template <typename S>
struct TileKernels {
    uint64_t (*forward)(const detail::Splats<S>&, const uint32_t*, uint32_t,
                        const detail::TileRegion&, const detail::ForwardPlanes<S>&);
    void (*backward)(const detail::Splats<S>&, const uint32_t*, uint32_t, const detail::TileRegion&,
                     const detail::BackwardPlanes<S>&, S*);
};

template <typename S>
uint64_t blendTileBaseline(const detail::Splats<S>& s, const uint32_t* list, uint32_t count,
                           const detail::TileRegion& tile, const detail::ForwardPlanes<S>& out) {
    return detail::blendTile(s, list, count, tile, out);
}
template <typename S>
void blendTileBackwardBaseline(const detail::Splats<S>& s, const uint32_t* list, uint32_t count,
                               const detail::TileRegion& tile, const detail::BackwardPlanes<S>& in,
                               S* out) {
    detail::blendTileBackward(s, list, count, tile, in, out);
}

#if defined(__x86_64__)
template <typename S>
[[gnu::target("avx2,fma")]] uint64_t blendTileAvx2(const detail::Splats<S>& s, const uint32_t* list,
                                                   uint32_t count, const detail::TileRegion& tile,
                                                   const detail::ForwardPlanes<S>& out) {
    return detail::blendTile(s, list, count, tile, out);
}
template <typename S>
[[gnu::target("avx2,fma")]] void blendTileBackwardAvx2(const detail::Splats<S>& s,
                                                       const uint32_t* list, uint32_t count,
                                                       const detail::TileRegion& tile,
                                                       const detail::BackwardPlanes<S>& in,
                                                       S* out) {
    detail::blendTileBackward(s, list, count, tile, in, out);
}
#endif

template <typename S>
TileKernels<S> tileKernels() {
#if defined(__x86_64__)
    static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    if (avx2) return {&blendTileAvx2<S>, &blendTileBackwardAvx2<S>};
#endif
    return {&blendTileBaseline<S>, &blendTileBackwardBaseline<S>};
}

// Per-Gaussian loops go in blocks: one parallelFor index per block keeps the hand-out cheap.
constexpr size_t kBlock = 4096;

template <typename Body>
void forBlocks(core::WorkerPool& pool, size_t n, Body&& body) {
    const size_t blocks = (n + kBlock - 1) / kBlock;
    pool.parallelFor(blocks, [&](size_t block, unsigned) {
        const size_t end = std::min(n, (block + 1) * kBlock);
        for (size_t i = block * kBlock; i < end; ++i) body(i);
    });
}

detail::TileRegion regionOf(size_t tile, int tilesX, const PinholeCamera& camera) {
    const int x0 = int(tile % size_t(tilesX)) * kTileSize,
              y0 = int(tile / size_t(tilesX)) * kTileSize;
    return {x0, y0, std::min(kTileSize, camera.width - x0), std::min(kTileSize, camera.height - y0),
            camera.width};
}

}  // namespace

template <typename Scalar>
const RenderedImage<Scalar>& RasterizerT<Scalar>::forward(const GaussianCloudT<Scalar>& cloud,
                                                          const PinholeCamera& camera,
                                                          const CameraPoseT<Scalar>& pose,
                                                          const RenderSettings& settings) {
    cloud_ = &cloud;
    camera_ = camera;
    pose_ = pose;
    settings_ = settings;
    for (size_t c = 0; c < 3; ++c)
        background_[c] = settings.background ? Scalar((*settings.background)[c]) : cloud.background[c];
    shDegree_ =
        settings.shDegree < 0 ? cloud.shDegree : std::min(settings.shDegree, cloud.shDegree);
    tilesX_ = (camera.width + kTileSize - 1) / kTileSize;
    tilesY_ = (camera.height + kTileSize - 1) / kTileSize;
    stats_ = {};
    project();
    binAndSort();
    blendTiles();
    return image_;
}

template <typename Scalar>
void RasterizerT<Scalar>::project() {
    const size_t n = cloud_->size();
    for (auto* v :
         {&u_, &v_, &conicA_, &conicB_, &conicC_, &opacity_, &red_, &green_, &blue_, &z_}) {
        v->resize(n);
    }
    radius_.resize(n);
    const detail::ViewGeometry<Scalar> view(camera_, pose_, settings_, shDegree_);
    forBlocks(pool_, n, [&](size_t i) {
        const auto p = detail::projectGaussian(*cloud_, i, view);
        radius_[i] = p.visible ? p.radius : 0;
        if (!p.visible) return;
        u_[i] = p.u, v_[i] = p.v;
        conicA_[i] = p.conicA, conicB_[i] = p.conicB, conicC_[i] = p.conicC;
        opacity_[i] = p.opacity;
        red_[i] = p.colour[0], green_[i] = p.colour[1], blue_[i] = p.colour[2];
        z_[i] = p.inCamera.z();
    });
}

template <typename Scalar>
void RasterizerT<Scalar>::binAndSort() {
    const size_t tiles = size_t(tilesX_) * size_t(tilesY_);
    const size_t n = cloud_->size();
    // The tile rectangle follows from (u, v, radius) as project() found it.
    auto rectOf = [&](size_t i) {
        return detail::tileRectOf(double(u_[i]), double(v_[i]), radius_[i], camera_.width,
                                  camera_.height);
    };
    tileStart_.assign(tiles + 1, 0);
    for (size_t i = 0; i < n; ++i) {
        if (radius_[i] == 0) continue;
        ++stats_.visible;
        const auto rect = rectOf(i);
        for (int ty = rect.y0; ty < rect.y1; ++ty) {
            for (int tx = rect.x0; tx < rect.x1; ++tx) ++tileStart_[size_t(ty) * tilesX_ + tx + 1];
        }
    }
    for (size_t t = 0; t < tiles; ++t) tileStart_[t + 1] += tileStart_[t];
    stats_.pairs = tileStart_[tiles];
    sortKey_.resize(stats_.pairs);
    gaussianOfPair_.resize(stats_.pairs);
    tileFill_.assign(tileStart_.begin(), tileStart_.end() - 1);
    for (size_t i = 0; i < n; ++i) {
        if (radius_[i] == 0) continue;
        const auto rect = rectOf(i);
        // Positive floats order as their bit patterns: depth high, index low (ties by index,
        // so the order never depends on the sort's stability).
        const uint64_t key = uint64_t(std::bit_cast<uint32_t>(float(z_[i]))) << 32 | uint64_t(i);
        for (int ty = rect.y0; ty < rect.y1; ++ty) {
            for (int tx = rect.x0; tx < rect.x1; ++tx)
                sortKey_[tileFill_[size_t(ty) * tilesX_ + tx]++] = key;
        }
    }
    pool_.parallelFor(tiles, [&](size_t t, unsigned) {
        std::sort(sortKey_.begin() + tileStart_[t], sortKey_.begin() + tileStart_[t + 1]);
        for (uint32_t k = tileStart_[t]; k < tileStart_[t + 1]; ++k) {
            gaussianOfPair_[k] = uint32_t(sortKey_[k] & 0xffffffffu);
        }
    });
}

template <typename Scalar>
detail::Splats<Scalar> RasterizerT<Scalar>::splatArrays() const {
    return {u_.data(),      v_.data(),       conicA_.data(), conicB_.data(),
            conicC_.data(), opacity_.data(), red_.data(),    green_.data(),
            blue_.data(),   z_.data(),       radius_.data()};
}

template <typename Scalar>
void RasterizerT<Scalar>::blendTiles() {
    const size_t pixels = size_t(camera_.width) * size_t(camera_.height);
    image_.width = camera_.width;
    image_.height = camera_.height;
    image_.colour.resize(3 * pixels);
    for (auto* plane :
         {&image_.alpha, &image_.depthSum, &image_.depth, &image_.medianDepth, &finalT_}) {
        plane->resize(pixels);
    }
    lastEntry_.resize(pixels);
    const detail::Splats<Scalar> splats = splatArrays();
    const detail::ForwardPlanes<Scalar> planes{image_.colour.data(),
                                               image_.colour.data() + pixels,
                                               image_.colour.data() + 2 * pixels,
                                               image_.alpha.data(),
                                               image_.depthSum.data(),
                                               image_.depth.data(),
                                               image_.medianDepth.data(),
                                               finalT_.data(),
                                               lastEntry_.data(),
                                               background_.data()};
    const size_t tiles = size_t(tilesX_) * size_t(tilesY_);
    overlapsOfTile_.resize(tiles);
    const auto kernels = tileKernels<Scalar>();
    pool_.parallelFor(tiles, [&](size_t t, unsigned) {
        const auto region = regionOf(t, tilesX_, camera_);
        const uint32_t begin = tileStart_[t];
        overlapsOfTile_[t] = kernels.forward(splats, gaussianOfPair_.data() + begin,
                                             tileStart_[t + 1] - begin, region, planes);
    });
    for (uint64_t o : overlapsOfTile_) stats_.overlaps += o;
}

template <typename Scalar>
void RasterizerT<Scalar>::backward(const ImageGradients<Scalar>& outputGradients,
                                   GaussianCloudT<Scalar>& gradients, Vector6* poseGradient,
                                   DensifyStats<Scalar>* densify) {
    const size_t n = cloud_->size();
    // Every entry is written below (zeros for Gaussians this view does not see), so the buffer
    // is only sized, not cleared first: clearing 1 M Gaussians' 38 values was 15 % of a step.
    gradients.shDegree = cloud_->shDegree;
    gradients.resize(n);
    blendTilesBackward(outputGradients);
    gatherPairGradients();

    const detail::ViewGeometry<Scalar> view(camera_, pose_, settings_, shDegree_);
    poseGradientOf_.resize(poseGradient ? (n + kBlock - 1) / kBlock : 0);
    const size_t blocks = (n + kBlock - 1) / kBlock;
    pool_.parallelFor(blocks, [&](size_t block, unsigned) {
        Vector6 poseSum = Vector6::Zero();
        const size_t end = std::min(n, (block + 1) * kBlock);
        for (size_t i = block * kBlock; i < end; ++i) {
            if (radius_[i] == 0) {
                detail::zeroGradient(gradients, i);
                continue;
            }
            const auto p = detail::projectGaussian(*cloud_, i, view);
            detail::projectGaussianBackward(*cloud_, i, view, p,
                                            gaussianGradient_.data() + kPairGradients * i,
                                            gradients, poseGradient ? &poseSum : nullptr);
        }
        if (poseGradient) poseGradientOf_[block] = poseSum;
    });
    if (poseGradient) {
        poseGradient->setZero();
        for (const auto& g : poseGradientOf_) *poseGradient += g;  // fixed order: deterministic
    }
    if (densify) {
        if (densify->visibleViews.size() != n) densify->reset(n);
        const Scalar halfW = Scalar(0.5 * camera_.width), halfH = Scalar(0.5 * camera_.height);
        forBlocks(pool_, n, [&](size_t i) {
            if (radius_[i] == 0) return;
            const Scalar* d = gaussianGradient_.data() + kPairGradients * i;
            densify->screenGradient[i] += std::hypot(d[0] * halfW, d[1] * halfH);
            densify->visibleViews[i] += 1;
            densify->maxRadiusPx[i] = std::max(densify->maxRadiusPx[i], Scalar(radius_[i]));
        });
    }
}

template <typename Scalar>
void RasterizerT<Scalar>::blendTilesBackward(const ImageGradients<Scalar>& g) {
    const size_t pixels = size_t(camera_.width) * size_t(camera_.height);
    const detail::Splats<Scalar> splats = splatArrays();
    const detail::BackwardPlanes<Scalar> planes{
        g.colour,   g.colour + pixels, g.colour + 2 * pixels, g.alpha,
        g.depthSum, finalT_.data(),    lastEntry_.data(),     background_.data()};
    pairGradient_.resize(kPairGradients * stats_.pairs);
    const auto kernels = tileKernels<Scalar>();
    pool_.parallelFor(size_t(tilesX_) * size_t(tilesY_), [&](size_t t, unsigned) {
        const uint32_t begin = tileStart_[t];
        kernels.backward(splats, gaussianOfPair_.data() + begin, tileStart_[t + 1] - begin,
                         regionOf(t, tilesX_, camera_), planes,
                         pairGradient_.data() + kPairGradients * size_t(begin));
    });
}

template <typename Scalar>
void RasterizerT<Scalar>::gatherPairGradients() {
    // Pairs in their sorted order, one thread: the sums come out the same on every run.
    gaussianGradient_.assign(kPairGradients * cloud_->size(), Scalar(0));
    for (size_t k = 0; k < stats_.pairs; ++k) {
        Scalar* to = gaussianGradient_.data() + kPairGradients * size_t(gaussianOfPair_[k]);
        const Scalar* from = pairGradient_.data() + kPairGradients * k;
        for (int m = 0; m < kPairGradients; ++m) to[m] += from[m];
    }
}

template class RasterizerT<float>;
template class RasterizerT<double>;

}  // namespace livgm::mapping::gaussians
