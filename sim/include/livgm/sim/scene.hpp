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
    // The same, testing only the shapes `among` (indices into shapes, ascending), which must
    // hold every shape the ray can meet: what shapesInCone gives. The result is the one above.
    std::optional<SceneHit> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                      double maxRange, const std::vector<uint32_t>& among) const;
    // Into `out`, ascending: the shapes that a ray can meet whose origin is within apexSlackM
    // of `apex` and whose direction is within halfAngle (radians) of the unit `axis` (more may
    // be listed, never fewer). A camera asks once per tile of pixels and frame, and tests each
    // pixel's ray against these alone.
    void shapesInCone(const Eigen::Vector3d& apex, const Eigen::Vector3d& axis, double halfAngle,
                      double apexSlackM, std::vector<uint32_t>& out) const;
    Eigen::AlignedBox3d bounds() const;

    // Caches each shape's bounding box, for the cheap test that rules most shapes out of a ray.
    // Called once the shapes are in place.
    void index();

    // A shape's bounding box, widened by a micrometre on every side.
    struct PaddedBox {
        double lo[3], hi[3];
    };

  private:
    struct Sphere {
        Eigen::Vector3d centre;
        double radius;
    };
    // `among`: ascending shape indices, a vector or a range.
    template <typename Indices>
    std::optional<SceneHit> nearest(const Indices& among, const Eigen::Vector3d& o,
                                    const Eigen::Vector3d& d, double maxRange) const;
    // Whether index() has seen the shapes as they are; a scene put together by hand without it
    // is still answered right, by testing every shape without the boxes.
    bool indexed() const { return paddedBoxes_.size() == shapes.size(); }

    std::vector<PaddedBox> paddedBoxes_;
    std::vector<Sphere> spheres_;  // around each padded box
};

// Reads a scene file; every error names the file, line and key.
core::Result<std::shared_ptr<const Scene>> loadScene(const std::string& path);
// A scene by name from the scene folder (sim/scenes/<name>.yaml).
core::Result<std::shared_ptr<const Scene>> loadNamedScene(const std::string& name);
// The names of the scenes in the scene folder.
std::vector<std::string> sceneNames();

}  // namespace livgm::sim
