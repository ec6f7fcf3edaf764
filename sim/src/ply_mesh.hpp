// SPDX-License-Identifier: MIT
// Triangle meshes from PLY files (ASCII or binary little-endian; vertex x y z, face lists).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "livgm/core/status.hpp"

namespace livgm::sim {

struct PlyMesh {
    std::vector<Eigen::Vector3d> vertices;
    std::vector<Eigen::Vector3i> triangles;  // polygons are fanned into triangles
};

core::Result<PlyMesh> readPlyMesh(const std::string& path);

}  // namespace livgm::sim
