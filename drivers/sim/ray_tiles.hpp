// SPDX-License-Identifier: MIT
// RayTiles: a camera's pixel rays grouped in square tiles, each with the cone that holds all of
// its rays. The renderer asks the scene once per tile which shapes such a cone can reach, and
// then tests each pixel against those alone.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace livgm::drivers::sim {

struct RayCone {
    Eigen::Vector3d axis;  // unit, in the camera body frame
    double halfAngle;      // radians: no ray of the tile is further from the axis
};

class RayTiles {
  public:
    static constexpr uint32_t kSize = 16;  // pixels on a side

    // `rays`: one unit ray per pixel, row after row.
    RayTiles(const std::vector<Eigen::Vector3d>& rays, uint32_t width, uint32_t height);

    uint32_t columns() const { return columns_; }
    uint32_t rows() const { return rows_; }
    const RayCone& cone(uint32_t tileRow, uint32_t tileColumn) const {
        return cones_[static_cast<size_t>(tileRow) * columns_ + tileColumn];
    }

  private:
    uint32_t columns_, rows_;
    std::vector<RayCone> cones_;
};

}  // namespace livgm::drivers::sim
