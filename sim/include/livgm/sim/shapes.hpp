// SPDX-License-Identifier: MIT
// The primitives scenes are built from: rectangles, boxes (yawed), vertical cylinders, spheres
// and triangle meshes. Each intersects rays, reports surface coordinates for its texture, and
// samples its own surface for the ground-truth structure.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

namespace livgm::sim {

struct ShapeHit {
    double t = 0;            // distance along the (unit) ray
    Eigen::Vector3d normal;  // unit, outward
    double u = 0, v = 0;     // surface coordinates in metres, for the texture
};

struct SurfaceSample {
    Eigen::Vector3d point;
    Eigen::Vector3d normal;
    double u, v;
};

class Shape {
  public:
    explicit Shape(int material) : material_(material) {}
    virtual ~Shape() = default;
    virtual std::optional<ShapeHit> intersect(const Eigen::Vector3d& origin,
                                              const Eigen::Vector3d& dir, double tMax) const = 0;
    virtual Eigen::AlignedBox3d bounds() const = 0;
    // Points on the surface about `spacing` metres apart (one per spacing² of area).
    virtual void sample(double spacing, std::vector<SurfaceSample>& out) const = 0;
    int material() const { return material_; }

  private:
    int material_;
};

// A flat rectangle: origin corner, two perpendicular edge vectors.
std::unique_ptr<Shape> makeRectangle(const Eigen::Vector3d& corner, const Eigen::Vector3d& edgeU,
                                     const Eigen::Vector3d& edgeV, int material);
// A box of `size` centred at `centre`, turned by `yaw` about z. `inside`: seen from within
// (a room's shell), so its faces' normals point inwards.
std::unique_ptr<Shape> makeBox(const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
                               double yaw, bool inside, int material);
std::unique_ptr<Shape> makeCylinder(const Eigen::Vector3d& baseCentre, double radius, double height,
                                    int material);
std::unique_ptr<Shape> makeSphere(const Eigen::Vector3d& centre, double radius, int material);
std::unique_ptr<Shape> makeMesh(std::vector<Eigen::Vector3d> vertices,
                                std::vector<Eigen::Vector3i> triangles, int material);

}  // namespace livgm::sim
