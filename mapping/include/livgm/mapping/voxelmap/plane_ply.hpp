// SPDX-License-Identifier: MIT
// The voxel map's planes as a binary PLY, one "plane" element each: mean (x y z), normal
// (nx ny nz), the 21 upper-triangle entries of the 6x6 covariance over (normal, mean) in row
// order (c00 c01 ... c55), the point count and the octree level. The Gaussian initialiser
// reads this file.
#pragma once

#include <string>
#include <vector>

#include "livgm/core/status.hpp"
#include "livgm/mapping/voxelmap/voxel_map.hpp"

namespace livgm::mapping {

core::Status writePlanesPly(const std::string& path, const std::vector<Plane>& planes);

}  // namespace livgm::mapping
