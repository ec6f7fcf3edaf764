// SPDX-License-Identifier: MIT
#include "livgm/sim/shapes.hpp"

#include <cmath>
#include <limits>

namespace livgm::sim {
namespace {

constexpr double kEpsilon = 1e-9;

class Rectangle final : public Shape {
  public:
    Rectangle(const Eigen::Vector3d& corner, const Eigen::Vector3d& edgeU,
              const Eigen::Vector3d& edgeV, int material)
        : Shape(material),
          corner_(corner),
          u_(edgeU.normalized()),
          v_(edgeV.normalized()),
          sizeU_(edgeU.norm()),
          sizeV_(edgeV.norm()),
          normal_(u_.cross(v_).normalized()) {}

    std::optional<ShapeHit> intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double tMax) const override {
        const double denom = normal_.dot(d);
        if (std::abs(denom) < kEpsilon) return std::nullopt;
        const double t = normal_.dot(corner_ - o) / denom;
        if (t <= kEpsilon || t >= tMax) return std::nullopt;
        const Eigen::Vector3d p = o + t * d - corner_;
        const double a = p.dot(u_), b = p.dot(v_);
        if (a < 0 || a > sizeU_ || b < 0 || b > sizeV_) return std::nullopt;
        // Texture coordinates in world metres along the edges, so neighbouring faces match scale.
        return ShapeHit{t, normal_, a + corner_.dot(u_), b + corner_.dot(v_)};
    }

    Eigen::AlignedBox3d bounds() const override {
        Eigen::AlignedBox3d box(corner_);
        box.extend(corner_ + sizeU_ * u_)
            .extend(corner_ + sizeV_ * v_)
            .extend(corner_ + sizeU_ * u_ + sizeV_ * v_);
        return box;
    }

    void sample(double spacing, std::vector<SurfaceSample>& out) const override {
        for (double a = spacing / 2; a < sizeU_; a += spacing) {
            for (double b = spacing / 2; b < sizeV_; b += spacing) {
                out.push_back(
                    {corner_ + a * u_ + b * v_, normal_, a + corner_.dot(u_), b + corner_.dot(v_)});
            }
        }
    }

    Eigen::Vector3d corner_, u_, v_;
    double sizeU_, sizeV_;
    Eigen::Vector3d normal_;
};

class Box final : public Shape {
  public:
    Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, double yaw, bool inside,
        int material)
        : Shape(material), centre_(centre), half_(size / 2), inside_(inside) {
        rotation_ = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }

    std::optional<ShapeHit> intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double tMax) const override {
        // Slab test in the box's own frame.
        const Eigen::Vector3d lo = rotation_.transpose() * (o - centre_),
                              ld = rotation_.transpose() * d;
        double tNear = -std::numeric_limits<double>::infinity(),
               tFar = std::numeric_limits<double>::infinity();
        int nearAxis = 0, farAxis = 0;
        for (int i = 0; i < 3; ++i) {
            if (std::abs(ld[i]) < kEpsilon) {
                if (std::abs(lo[i]) > half_[i]) return std::nullopt;
                continue;
            }
            double t0 = (-half_[i] - lo[i]) / ld[i], t1 = (half_[i] - lo[i]) / ld[i];
            if (t0 > t1) std::swap(t0, t1);
            if (t0 > tNear) tNear = t0, nearAxis = i;
            if (t1 < tFar) tFar = t1, farAxis = i;
        }
        if (tNear > tFar) return std::nullopt;
        // From outside the first face counts; from inside (a room) the exit face does.
        const bool fromInside = tNear <= kEpsilon;
        const double t = fromInside ? tFar : tNear;
        const int axis = fromInside ? farAxis : nearAxis;
        if (t <= kEpsilon || t >= tMax) return std::nullopt;
        const Eigen::Vector3d local = lo + t * ld;
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[axis] = local[axis] > 0 ? 1 : -1;
        if (inside_) n = -n;
        const auto [u, v] = faceCoordinates(local, axis);
        return ShapeHit{t, rotation_ * n, u, v};
    }

    Eigen::AlignedBox3d bounds() const override {
        Eigen::AlignedBox3d box;
        for (int c = 0; c < 8; ++c) {
            const Eigen::Vector3d corner((c & 1 ? 1 : -1) * half_.x(), (c & 2 ? 1 : -1) * half_.y(),
                                         (c & 4 ? 1 : -1) * half_.z());
            box.extend(centre_ + rotation_ * corner);
        }
        return box;
    }

    void sample(double spacing, std::vector<SurfaceSample>& out) const override {
        for (int axis = 0; axis < 3; ++axis) {
            const int a = (axis + 1) % 3, b = (axis + 2) % 3;
            for (int side = -1; side <= 1; side += 2) {
                for (double x = -half_[a] + spacing / 2; x < half_[a]; x += spacing) {
                    for (double y = -half_[b] + spacing / 2; y < half_[b]; y += spacing) {
                        Eigen::Vector3d local;
                        local[axis] = side * half_[axis], local[a] = x, local[b] = y;
                        Eigen::Vector3d n = Eigen::Vector3d::Zero();
                        n[axis] = inside_ ? -side : side;
                        const auto [u, v] = faceCoordinates(local, axis);
                        out.push_back({centre_ + rotation_ * local, rotation_ * n, u, v});
                    }
                }
            }
        }
    }

  private:
    std::pair<double, double> faceCoordinates(const Eigen::Vector3d& local, int axis) const {
        if (axis == 0) return {local.y() + half_.y(), local.z() + half_.z()};
        if (axis == 1) return {local.x() + half_.x(), local.z() + half_.z()};
        return {local.x() + half_.x(), local.y() + half_.y()};
    }
    Eigen::Vector3d centre_, half_;
    Eigen::Matrix3d rotation_;
    bool inside_;
};

class Cylinder final : public Shape {
  public:
    Cylinder(const Eigen::Vector3d& base, double radius, double height, int material)
        : Shape(material), base_(base), radius_(radius), height_(height) {}

    std::optional<ShapeHit> intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double tMax) const override {
        std::optional<ShapeHit> best;
        const Eigen::Vector2d oc = o.head<2>() - base_.head<2>(), dxy = d.head<2>();
        const double a = dxy.squaredNorm(), b = 2 * oc.dot(dxy),
                     c = oc.squaredNorm() - radius_ * radius_;
        const double disc = b * b - 4 * a * c;
        if (a > kEpsilon && disc >= 0) {
            const double t = (-b - std::sqrt(disc)) / (2 * a);
            const double z = o.z() + t * d.z() - base_.z();
            if (t > kEpsilon && t < tMax && z >= 0 && z <= height_) {
                const Eigen::Vector3d p = o + t * d;
                const Eigen::Vector3d n =
                    Eigen::Vector3d(p.x() - base_.x(), p.y() - base_.y(), 0) / radius_;
                best = ShapeHit{t, n, std::atan2(n.y(), n.x()) * radius_, z};
            }
        }
        // The top cap (objects stand on the floor: the bottom is never seen).
        if (std::abs(d.z()) > kEpsilon) {
            const double t = (base_.z() + height_ - o.z()) / d.z();
            const Eigen::Vector3d p = o + t * d;
            if (t > kEpsilon && t < std::min(tMax, best ? best->t : tMax) &&
                (p.head<2>() - base_.head<2>()).squaredNorm() <= radius_ * radius_) {
                best = ShapeHit{t, Eigen::Vector3d::UnitZ(), p.x(), p.y()};
            }
        }
        return best;
    }

    Eigen::AlignedBox3d bounds() const override {
        return Eigen::AlignedBox3d(base_ - Eigen::Vector3d(radius_, radius_, 0),
                                   base_ + Eigen::Vector3d(radius_, radius_, height_));
    }

    void sample(double spacing, std::vector<SurfaceSample>& out) const override {
        const int around = std::max(8, static_cast<int>(std::ceil(2 * M_PI * radius_ / spacing)));
        for (int i = 0; i < around; ++i) {
            const double angle = 2 * M_PI * (i + 0.5) / around;
            const Eigen::Vector3d n(std::cos(angle), std::sin(angle), 0);
            for (double z = spacing / 2; z < height_; z += spacing) {
                out.push_back(
                    {base_ + radius_ * n + Eigen::Vector3d(0, 0, z), n, angle * radius_, z});
            }
        }
        for (double x = -radius_; x <= radius_; x += spacing) {
            for (double y = -radius_; y <= radius_; y += spacing) {
                if (x * x + y * y > radius_ * radius_) continue;
                const Eigen::Vector3d p = base_ + Eigen::Vector3d(x, y, height_);
                out.push_back({p, Eigen::Vector3d::UnitZ(), p.x(), p.y()});
            }
        }
    }

  private:
    Eigen::Vector3d base_;
    double radius_, height_;
};

class Sphere final : public Shape {
  public:
    Sphere(const Eigen::Vector3d& centre, double radius, int material)
        : Shape(material), centre_(centre), radius_(radius) {}

    std::optional<ShapeHit> intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double tMax) const override {
        const Eigen::Vector3d oc = o - centre_;
        const double b = oc.dot(d), c = oc.squaredNorm() - radius_ * radius_;
        const double disc = b * b - c;
        if (disc < 0) return std::nullopt;
        const double t = -b - std::sqrt(disc);
        if (t <= kEpsilon || t >= tMax) return std::nullopt;
        const Eigen::Vector3d n = (o + t * d - centre_) / radius_;
        return ShapeHit{t, n, std::atan2(n.y(), n.x()) * radius_,
                        std::asin(std::clamp(n.z(), -1.0, 1.0)) * radius_};
    }

    Eigen::AlignedBox3d bounds() const override {
        return Eigen::AlignedBox3d(centre_ - Eigen::Vector3d::Constant(radius_),
                                   centre_ + Eigen::Vector3d::Constant(radius_));
    }

    void sample(double spacing, std::vector<SurfaceSample>& out) const override {
        const int rings = std::max(4, static_cast<int>(std::ceil(M_PI * radius_ / spacing)));
        for (int r = 0; r < rings; ++r) {
            const double lat = -M_PI / 2 + M_PI * (r + 0.5) / rings;
            const int around = std::max(
                4, static_cast<int>(std::ceil(2 * M_PI * radius_ * std::cos(lat) / spacing)));
            for (int i = 0; i < around; ++i) {
                const double lon = -M_PI + 2 * M_PI * (i + 0.5) / around;
                const Eigen::Vector3d n(std::cos(lat) * std::cos(lon),
                                        std::cos(lat) * std::sin(lon), std::sin(lat));
                out.push_back({centre_ + radius_ * n, n, lon * radius_, lat * radius_});
            }
        }
    }

  private:
    Eigen::Vector3d centre_;
    double radius_;
};

class Mesh final : public Shape {
  public:
    Mesh(std::vector<Eigen::Vector3d> vertices, std::vector<Eigen::Vector3i> triangles,
         int material)
        : Shape(material), vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
        for (const auto& v : vertices_) bounds_.extend(v);
    }

    std::optional<ShapeHit> intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                      double tMax) const override {
        if (!hitsBounds(o, d, tMax)) return std::nullopt;
        std::optional<ShapeHit> best;
        for (const auto& tri : triangles_) {
            // Möller–Trumbore.
            const Eigen::Vector3d& a = vertices_[tri[0]];
            const Eigen::Vector3d e1 = vertices_[tri[1]] - a, e2 = vertices_[tri[2]] - a;
            const Eigen::Vector3d p = d.cross(e2);
            const double det = e1.dot(p);
            if (std::abs(det) < kEpsilon) continue;
            const Eigen::Vector3d s = o - a;
            const double bu = s.dot(p) / det;
            if (bu < 0 || bu > 1) continue;
            const Eigen::Vector3d q = s.cross(e1);
            const double bv = d.dot(q) / det;
            if (bv < 0 || bu + bv > 1) continue;
            const double t = e2.dot(q) / det;
            if (t <= kEpsilon || t >= (best ? best->t : tMax)) continue;
            const Eigen::Vector3d n = e1.cross(e2).normalized();
            const Eigen::Vector3d hit = o + t * d;
            const auto [u, v] = planarCoordinates(hit, n);
            best = ShapeHit{t, n, u, v};
        }
        return best;
    }

    Eigen::AlignedBox3d bounds() const override { return bounds_; }

    void sample(double spacing, std::vector<SurfaceSample>& out) const override {
        for (const auto& tri : triangles_) {
            const Eigen::Vector3d& a = vertices_[tri[0]];
            const Eigen::Vector3d e1 = vertices_[tri[1]] - a, e2 = vertices_[tri[2]] - a;
            const Eigen::Vector3d n = e1.cross(e2).normalized();
            const int steps =
                std::max(1, static_cast<int>(std::ceil(std::max(e1.norm(), e2.norm()) / spacing)));
            for (int i = 0; i < steps; ++i) {
                for (int j = 0; i + j < steps; ++j) {
                    const Eigen::Vector3d p =
                        a + e1 * ((i + 1.0 / 3) / steps) + e2 * ((j + 1.0 / 3) / steps);
                    const auto [u, v] = planarCoordinates(p, n);
                    out.push_back({p, n, u, v});
                }
            }
        }
    }

  private:
    bool hitsBounds(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tMax) const {
        double t0 = 0, t1 = tMax;
        for (int i = 0; i < 3; ++i) {
            const double inv = 1.0 / d[i];
            double a = (bounds_.min()[i] - o[i]) * inv, b = (bounds_.max()[i] - o[i]) * inv;
            if (a > b) std::swap(a, b);
            t0 = std::max(t0, a), t1 = std::min(t1, b);
            if (t0 > t1) return false;
        }
        return true;
    }
    // Texture coordinates: the point projected onto the plane that the normal faces most.
    static std::pair<double, double> planarCoordinates(const Eigen::Vector3d& p,
                                                       const Eigen::Vector3d& n) {
        const Eigen::Vector3d a = n.cwiseAbs();
        if (a.x() >= a.y() && a.x() >= a.z()) return {p.y(), p.z()};
        if (a.y() >= a.z()) return {p.x(), p.z()};
        return {p.x(), p.y()};
    }
    std::vector<Eigen::Vector3d> vertices_;
    std::vector<Eigen::Vector3i> triangles_;
    Eigen::AlignedBox3d bounds_;
};

}  // namespace

std::unique_ptr<Shape> makeRectangle(const Eigen::Vector3d& c, const Eigen::Vector3d& u,
                                     const Eigen::Vector3d& v, int m) {
    return std::make_unique<Rectangle>(c, u, v, m);
}
std::unique_ptr<Shape> makeBox(const Eigen::Vector3d& c, const Eigen::Vector3d& s, double yaw,
                               bool inside, int m) {
    return std::make_unique<Box>(c, s, yaw, inside, m);
}
std::unique_ptr<Shape> makeCylinder(const Eigen::Vector3d& b, double r, double h, int m) {
    return std::make_unique<Cylinder>(b, r, h, m);
}
std::unique_ptr<Shape> makeSphere(const Eigen::Vector3d& c, double r, int m) {
    return std::make_unique<Sphere>(c, r, m);
}
std::unique_ptr<Shape> makeMesh(std::vector<Eigen::Vector3d> v, std::vector<Eigen::Vector3i> t,
                                int m) {
    return std::make_unique<Mesh>(std::move(v), std::move(t), m);
}

}  // namespace livgm::sim
