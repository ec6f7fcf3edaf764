// SPDX-License-Identifier: MIT
// Scene: the synthetic world's geometry and materials, read from a YAML file under sim/scenes/,
// with the handheld walk that suits it.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "livgm/core/status.hpp"
#include "livgm/sim/material.hpp"
#include "livgm/sim/shapes.hpp"

namespace livgm::sim {

struct SceneHit {
    double range = 0;
    Eigen::Vector3d point, normal;
    double u = 0, v = 0;
    const Material* material = nullptr;
};

struct WalkPath {
    std::vector<Eigen::Vector2d> waypoints;  // the walk passes through these, in order
    bool loop = true;                        // back to the first at the end
    double heightM = 1.4;                    // of the rig above the floor
};

class Scene {
  public:
    std::string name;
    std::string description;
    std::string sourceFile;
    std::vector<Material> materials;
    std::vector<std::unique_ptr<Shape>> shapes;
    WalkPath walk;

    // The nearest surface along a unit ray, any material.
    std::optional<SceneHit> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                      double maxRange) const;
    Eigen::AlignedBox3d bounds() const;

    // Caches each shape's bounding box, for the cheap test that rules most shapes out of a ray.
    // Called once the shapes are in place.
    void index();

  private:
    std::vector<Eigen::AlignedBox3d> boxes_;
};

// Reads a scene file; every error names the file, line and key.
core::Result<std::shared_ptr<const Scene>> loadScene(const std::string& path);
// A scene by name from the scene folder (sim/scenes/<name>.yaml).
core::Result<std::shared_ptr<const Scene>> loadNamedScene(const std::string& name);
// The names of the scenes in the scene folder.
std::vector<std::string> sceneNames();

}  // namespace livgm::sim
