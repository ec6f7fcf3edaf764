// SPDX-License-Identifier: MIT
#include "livgm/sim/material.hpp"

#include <algorithm>
#include <cmath>

namespace livgm::sim {
namespace {

double hash(int64_t a, int64_t b) {
    uint64_t h = static_cast<uint64_t>(a) * 0x9E3779B97F4A7C15ull ^
                 static_cast<uint64_t>(b) * 0xC2B2AE3D27D4EB4Full;
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

// Smooth value noise: bilinear between hashed lattice values.
double valueNoise(double u, double v) {
    const double fu = std::floor(u), fv = std::floor(v);
    const auto iu = static_cast<int64_t>(fu), iv = static_cast<int64_t>(fv);
    const double su = u - fu, sv = v - fv;
    const double a = hash(iu, iv), b = hash(iu + 1, iv), c = hash(iu, iv + 1),
                 d = hash(iu + 1, iv + 1);
    const double x = su * su * (3 - 2 * su), y = sv * sv * (3 - 2 * sv);
    return (a * (1 - x) + b * x) * (1 - y) + (c * (1 - x) + d * x) * y;
}

// Pattern value in [-1, 1] at the pattern's own scale.
double pattern(const Texture& t, double u, double v) {
    const double s = t.scaleM;
    switch (t.pattern) {
        case TexturePattern::Plain:
            return 0;
        case TexturePattern::Checker:
            return ((static_cast<int64_t>(std::floor(u / s)) +
                     static_cast<int64_t>(std::floor(v / s))) &
                    1)
                       ? 1
                       : -1;
        case TexturePattern::Stripes:
            return std::sin(2 * M_PI * u / s);
        case TexturePattern::Bricks: {
            const double row = std::floor(v / (s / 2));
            const double uu = u / s + 0.5 * (static_cast<int64_t>(row) & 1);
            const double mortar =
                std::min({uu - std::floor(uu), std::ceil(uu) - uu, (v / (s / 2)) - row});
            return mortar < 0.04 ? -1
                                 : 0.6 * (hash(static_cast<int64_t>(std::floor(uu)),
                                               static_cast<int64_t>(row)) -
                                          0.5);
        }
        case TexturePattern::Noise:
            return 2 * valueNoise(u / s, v / s) - 1;
    }
    return 0;
}

}  // namespace

Eigen::Vector3d albedo(const Material& m, double u, double v) {
    // The pattern, plus octaves of finer noise down to ~1 cm: a photometric optimiser needs
    // gradients at every scale a pixel can see.
    double value = m.texture.contrast * pattern(m.texture, u, v);
    value += 0.12 * (2 * valueNoise(u / 0.06, v / 0.06) - 1);
    value += 0.06 * (2 * valueNoise(u / 0.015, v / 0.015) - 1);
    const double gain = std::clamp(1 + value, 0.05, 2.0);
    return (m.colour * gain).cwiseMin(1.0).cwiseMax(0.0);
}

Eigen::Vector3d shade(const Material& m, double u, double v, const Eigen::Vector3d& n,
                      const Eigen::Vector3d& view) {
    static const Eigen::Vector3d kSun = Eigen::Vector3d(0.3, 0.2, 0.93).normalized();
    const Eigen::Vector3d normal = n.dot(view) > 0 ? Eigen::Vector3d(-n) : n;  // face the viewer
    const double diffuse = 0.55 + 0.45 * std::max(0.0, normal.dot(kSun));
    Eigen::Vector3d c = albedo(m, u, v) * diffuse;
    if (m.kind == MaterialKind::Glossy) {
        const Eigen::Vector3d mirrored = view - 2 * view.dot(normal) * normal;
        c += Eigen::Vector3d::Constant(m.specular *
                                       std::pow(std::max(0.0, mirrored.dot(kSun)), m.shininess));
    } else if (m.kind == MaterialKind::Glass) {
        // Mostly the tint behind it (drawn here), partly the sky it mirrors.
        const Eigen::Vector3d mirrored = view - 2 * view.dot(normal) * normal;
        const Eigen::Vector3d sky(0.55 + 0.3 * std::max(0.0, mirrored.z()), 0.7, 0.9);
        c = (1 - m.glassReflectance) * c + m.glassReflectance * sky;
    }
    return c.cwiseMin(1.0).cwiseMax(0.0);
}

}  // namespace livgm::sim
