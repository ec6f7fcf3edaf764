// SPDX-License-Identifier: MIT
#include "ray_tiles.hpp"

#include <algorithm>
#include <cmath>

namespace livgm::drivers::sim {

RayTiles::RayTiles(const std::vector<Eigen::Vector3d>& rays, uint32_t width, uint32_t height)
    : columns_((width + kSize - 1) / kSize), rows_((height + kSize - 1) / kSize) {
    cones_.reserve(static_cast<size_t>(columns_) * rows_);
    for (uint32_t tr = 0; tr < rows_; ++tr) {
        for (uint32_t tc = 0; tc < columns_; ++tc) {
            const uint32_t v0 = tr * kSize, v1 = std::min(height, v0 + kSize);
            const uint32_t u0 = tc * kSize, u1 = std::min(width, u0 + kSize);
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();
            for (uint32_t v = v0; v < v1; ++v)
                for (uint32_t u = u0; u < u1; ++u) sum += rays[static_cast<size_t>(v) * width + u];
            const Eigen::Vector3d axis = sum.normalized();
            double leastCosine = 1;
            for (uint32_t v = v0; v < v1; ++v)
                for (uint32_t u = u0; u < u1; ++u)
                    leastCosine = std::min(leastCosine, axis.dot(rays[static_cast<size_t>(v) * width + u]));
            // acos loses about 1e-8 rad near 1; the scene's test adds a margin far above that.
            cones_.push_back({axis, std::acos(std::clamp(leastCosine, -1.0, 1.0))});
        }
    }
}

}  // namespace livgm::drivers::sim
