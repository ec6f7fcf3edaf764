// SPDX-License-Identifier: MIT
// GaussianCloud: the map's 3D Gaussians as raw, optimised parameters, one array per component
// (structure of arrays: the rasterizer's per-Gaussian loops then read contiguous memory). The
// values are the pre-activation ones of the 3DGS PLY: log-scales, an opacity logit, a
// quaternion that need not be unit, SH coefficients with the +0.5 offset applied at render
// time. The same type holds gradients (one entry per parameter).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace livgm::mapping::gaussians {

inline constexpr int kMaxShDegree = 3;
constexpr int shCoefficients(int degree) { return (degree + 1) * (degree + 1); }

template <typename Scalar>
struct GaussianCloudT {
    int shDegree = 0;                             // 0..3; 2 in the paper (27 SH values)
    std::array<std::vector<Scalar>, 3> mean;      // world, metres
    std::array<std::vector<Scalar>, 3> logScale;  // s = exp(logScale), metres
    std::array<std::vector<Scalar>, 4> rotation;  // quaternion w, x, y, z (normalised on use)
    std::vector<Scalar> opacityLogit;             // o = sigmoid(opacityLogit)
    // shCoefficients(shDegree) × 3 per Gaussian: coefficient-major, channel fastest
    // (k0.r k0.g k0.b k1.r ...), so one Gaussian's colour is one contiguous read.
    std::vector<Scalar> sh;
    // Linear RGB where no Gaussian covers a pixel: what no sensor saw (the sky, what lies
    // beyond the walk's views). Part of the map, as the trainer learns it; black by default.
    std::array<Scalar, 3> background{0, 0, 0};

    size_t size() const { return opacityLogit.size(); }
    int coefficients() const { return shCoefficients(shDegree); }
    Scalar* shOf(size_t i) { return sh.data() + i * 3 * coefficients(); }
    const Scalar* shOf(size_t i) const { return sh.data() + i * 3 * coefficients(); }

    void resize(size_t n) {
        for (auto& v : mean) v.resize(n);
        for (auto& v : logScale) v.resize(n);
        for (auto& v : rotation) v.resize(n);
        opacityLogit.resize(n);
        sh.resize(n * 3 * coefficients());
    }

    // Appends `from`'s Gaussians [first, from.size()); both clouds must have one SH degree.
    void append(const GaussianCloudT& from, size_t first) {
        for (int k = 0; k < 3; ++k) {
            mean[k].insert(mean[k].end(), from.mean[k].begin() + first, from.mean[k].end());
            logScale[k].insert(logScale[k].end(), from.logScale[k].begin() + first, from.logScale[k].end());
        }
        for (int k = 0; k < 4; ++k)
            rotation[k].insert(rotation[k].end(), from.rotation[k].begin() + first, from.rotation[k].end());
        opacityLogit.insert(opacityLogit.end(), from.opacityLogit.begin() + first, from.opacityLogit.end());
        sh.insert(sh.end(), from.sh.begin() + first * 3 * coefficients(), from.sh.end());
    }
};

using GaussianCloud = GaussianCloudT<float>;

}  // namespace livgm::mapping::gaussians
