// SPDX-License-Identifier: MIT
#include "sim_camera.hpp"

#include "livgm/drivers/camera_info.hpp"
#include "livgm/drivers/simulated_camera.hpp"
#include "livgm/sim/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <thread>

namespace livgm::drivers::sim {
namespace {

// Inverts plumb-bob distortion by fixed-point iteration: distorted normalised coordinates in,
// undistorted out. Ten rounds converge far below a pixel for the coefficients of real lenses.
Eigen::Vector2d undistort(const Eigen::Vector2d& distorted, const std::vector<double>& d) {
    const double k1 = d[0], k2 = d[1], p1 = d[2], p2 = d[3], k3 = d[4];
    Eigen::Vector2d p = distorted;
    for (int i = 0; i < 10; ++i) {
        const double x = p.x(), y = p.y(), r2 = x * x + y * y;
        const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
        const Eigen::Vector2d tangential(2 * p1 * x * y + p2 * (r2 + 2 * x * x),
                                         p1 * (r2 + 2 * y * y) + 2 * p2 * x * y);
        p = (distorted - tangential) / radial;
    }
    return p;
}

// The encodings the camera renders, told apart once per frame rather than once per pixel.
enum class Rendered { Depth16, Bayer, Mono, Rgb };

Rendered renderedOf(const std::string& encoding) {
    if (encoding == "16UC1") return Rendered::Depth16;
    if (encoding == "bayer_rggb8") return Rendered::Bayer;
    if (encoding == "mono8") return Rendered::Mono;
    return Rendered::Rgb;
}

// What writePixel writes per pixel.
uint32_t bytesPerPixelOf(Rendered format) {
    if (format == Rendered::Depth16) return 2;
    return format == Rendered::Rgb ? 3 : 1;
}

// Pixel (u, v) of `image` from what its ray met; `forward` is the ray's component along the
// optical axis.
void writePixel(core::Image& image, Rendered format, uint32_t u, uint32_t v,
                const std::optional<SurfaceHit>& hit, double forward, double maxRangeM) {
    uint8_t* row = &image.data[static_cast<size_t>(v) * image.step];
    if (format == Rendered::Depth16) {
        // Depth along the optical axis in mm, 0: no return.
        const double z = hit ? hit->range * forward : 0;
        const auto mm = static_cast<uint16_t>(z > 0 && z <= maxRangeM ? std::lround(z * 1000) : 0);
        row[u * 2] = static_cast<uint8_t>(mm), row[u * 2 + 1] = static_cast<uint8_t>(mm >> 8);
        return;
    }
    const auto toByte = [](double c) {
        return static_cast<uint8_t>(std::clamp(c * 255.0, 0.0, 255.0));
    };
    const Eigen::Vector3d rgb = hit ? hit->rgb : Eigen::Vector3d(0.55, 0.7, 0.9);  // open sky
    if (format == Rendered::Bayer) {
        // RGGB: R on even rows and columns, B on odd ones, G elsewhere.
        const int channel = (v % 2 == 0) ? (u % 2 == 0 ? 0 : 1) : (u % 2 == 0 ? 1 : 2);
        row[u] = toByte(rgb[channel]);
    } else if (format == Rendered::Mono) {
        row[u] = toByte(rgb.mean());
    } else {
        uint8_t* out = &row[u * 3];
        out[0] = toByte(rgb.x()), out[1] = toByte(rgb.y()), out[2] = toByte(rgb.z());
    }
}

// Within the exposure, each pixel takes one of this many poses spread over the exposure time,
// chosen by a hash of the pixel: motion blurs the image as a long exposure does, for the cost
// of one ray per pixel.
constexpr int kStrata = 4;

// One row's camera poses, one per exposure stratum.
struct StrataPoses {
    std::array<Eigen::Matrix3d, kStrata> rotations;
    std::array<Eigen::Vector3d, kStrata> origins;
};

// How far a band's rows stray from its middle row, per stratum: the turn (radians) and shift
// (metres) by which the cones of the middle row's tiles must widen to hold every row's rays.
struct BandSpread {
    std::array<double, kStrata> turn{}, shift{};
};

BandSpread spreadOf(std::span<const StrataPoses> rows, const StrataPoses& middle) {
    BandSpread spread;
    for (const StrataPoses& row : rows) {
        for (int k = 0; k < kStrata; ++k) {
            const Eigen::AngleAxisd step(middle.rotations[k].transpose() * row.rotations[k]);
            spread.turn[k] = std::max(spread.turn[k], std::abs(step.angle()));
            spread.shift[k] = std::max(spread.shift[k], (row.origins[k] - middle.origins[k]).norm());
        }
    }
    return spread;
}

}  // namespace

SimCamera::SimCamera(const core::CameraDescription& description, std::shared_ptr<const World> world)
    : PeriodicDevice(description.name, periodOf(description.rateHz), world->clockOrigin()),
      description_(description),
      world_(std::move(world)),
      bodyFromCamera_(toIsometry(description.extrinsic)) {
    const auto [fx, fy, cx, cy] = description_.intrinsics;
    rays_.reserve(static_cast<size_t>(description_.width) * description_.height);
    for (uint32_t v = 0; v < description_.height; ++v) {
        for (uint32_t u = 0; u < description_.width; ++u) {
            const Eigen::Vector2d n =
                undistort({(u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy}, description_.distortion);
            // Optical frame (z forward, x right, y down) to the camera body frame (x forward,
            // y left, z up), so a zero extrinsic looks where the rig walks.
            rays_.push_back(Eigen::Vector3d(1, -n.x(), -n.y()).normalized());
        }
    }
    tiles_ = std::make_unique<RayTiles>(rays_, description_.width, description_.height);
}

core::CameraInfo SimCamera::cameraInfo() const { return cameraInfoOf(description_); }

void SimCamera::renderBands(core::Stamp stamp, const Eigen::Isometry3d* fixed, core::Image& image,
                            std::atomic<uint32_t>& nextBand) const {
    const bool rolling = description_.shutter == "rolling" && !fixed;
    const uint32_t w = image.width;
    const Rendered format = renderedOf(image.encoding);
    const bool depth = format == Rendered::Depth16;
    // Global shutter: every row at the stamp (mid-exposure). Rolling: row v read out at its
    // own time around the stamp (which is the middle row's).
    const auto posesFor = [&](uint32_t row) {
        StrataPoses p;
        if (fixed) {
            p.rotations.fill(fixed->linear() * bodyFromCamera_.linear());
            p.origins.fill(*fixed * bodyFromCamera_.translation());
            return p;
        }
        const double rowNs = rolling ? (static_cast<double>(row) - image.height / 2.0) *
                                           description_.lineTimeUs * 1e3
                                     : 0;
        for (int k = 0; k < kStrata; ++k) {
            // A time-of-flight depth frame is taken as one instant.
            const double exposureNs = depth ? 0 : description_.exposureUs * 1e3;
            const double withinNs = ((k + 0.5) / kStrata - 0.5) * exposureNs;
            const RigPose pose =
                world_->poseAt(stamp - description_.timeOffset +
                               core::Duration(static_cast<int64_t>(rowNs + withinNs)));
            p.rotations[k] = pose.orientation * bodyFromCamera_.linear();
            p.origins[k] = pose.position + pose.orientation * bodyFromCamera_.translation();
        }
        return p;
    };
    const StrataPoses still = posesFor(image.height / 2);
    std::array<StrataPoses, RayTiles::kSize> rowPoses;
    std::array<std::vector<uint32_t>, kStrata> among;  // per stratum: the shapes a tile can see
    const ::livgm::sim::Scene& scene = world_->scene();
    for (uint32_t band = nextBand++; band < tiles_->rows(); band = nextBand++) {
        const uint32_t v0 = band * RayTiles::kSize,
                       v1 = std::min(image.height, v0 + RayTiles::kSize);
        for (uint32_t v = v0; v < v1; ++v) rowPoses[v - v0] = rolling ? posesFor(v) : still;
        // Each stratum's cones start from the band's middle row, widened by how far the band's
        // other rows stray from it.
        const StrataPoses& middle = rowPoses[(v1 - v0) / 2];
        const BandSpread spread =
            rolling ? spreadOf(std::span(rowPoses).first(v1 - v0), middle) : BandSpread{};
        for (uint32_t column = 0; column < tiles_->columns(); ++column) {
            const RayCone& cone = tiles_->cone(band, column);
            for (int k = 0; k < kStrata; ++k) {
                scene.shapesInCone(middle.origins[k], middle.rotations[k] * cone.axis,
                                   cone.halfAngle + spread.turn[k], spread.shift[k], among[k]);
            }
            const uint32_t u0 = column * RayTiles::kSize, u1 = std::min(w, u0 + RayTiles::kSize);
            for (uint32_t v = v0; v < v1; ++v) {
                const StrataPoses& poses = rowPoses[v - v0];
                for (uint32_t u = u0; u < u1; ++u) {
                    const Eigen::Vector3d& ray = rays_[v * w + u];
                    const int k = static_cast<int>(((u * 73856093u) ^ (v * 19349663u)) % kStrata);
                    const auto hit = world_->raycast(
                        poses.origins[k], poses.rotations[k] * ray,
                        depth ? description_.maxRangeM / ray.x() : 1e3, among[k]);
                    writePixel(image, format, u, v, hit, ray.x(), description_.maxRangeM);
                }
            }
        }
    }
}

std::shared_ptr<core::Image> SimCamera::render(core::Stamp stamp) const {
    // The exposure is centred on the stamp (see renderRows for the blur it brings).
    return renderImage(stamp, nullptr);
}

std::shared_ptr<core::Image> SimCamera::renderAt(const Eigen::Isometry3d& worldFromBody, core::Stamp stamp) const {
    return renderImage(stamp, &worldFromBody);
}

std::shared_ptr<core::Image> SimCamera::renderImage(core::Stamp stamp, const Eigen::Isometry3d* fixed) const {
    const uint32_t bytesPerPixel = bytesPerPixelOf(renderedOf(description_.encoding));

    auto image = std::make_shared<core::Image>();
    image->header.stamp = stamp;
    image->header.frameId = description_.frameId;
    image->width = description_.width;
    image->height = description_.height;
    image->encoding = description_.encoding;
    image->step = description_.width * bytesPerPixel;
    image->data.resize(static_cast<size_t>(image->step) * image->height);
    // Bands of rows are independent and the world is const: render them on every core. Each
    // worker takes the next band left, so one that the other devices' work slows down takes
    // fewer, and all finish together.
    const uint32_t workers = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
    std::atomic<uint32_t> nextBand{0};
    std::vector<std::thread> threads;
    for (uint32_t k = 1; k < workers; ++k) {
        threads.emplace_back([&] { renderBands(stamp, fixed, *image, nextBand); });
    }
    renderBands(stamp, fixed, *image, nextBand);
    for (auto& t : threads) t.join();
    return image;
}

void SimCamera::produce(core::Stamp stamp) {
    // A frame depends on its stamp alone, so one rendered ahead is the frame rendered now. Live,
    // a late device thread can skip a grid point; then the frame ahead is not this one.
    std::shared_ptr<core::Image> image;
    if (next_ && next_->stamp == stamp) {
        image = next_->image.get();
    } else {
        next_.reset();  // waits for a frame that is no longer wanted
        image = render(stamp);
    }
    const core::Stamp following = stamp + period();
    next_ = NextFrame{following, std::async(std::launch::async, [this, following] { return render(following); })};
    image->header.receiveTime = receiveTimeFor(stamp);

    auto info = std::make_shared<core::CameraInfo>(cameraInfo());
    info->header = image->header;
    ++frames_;
    bus().publish({description_.topicPrefix + "/image_raw", std::move(image)});
    bus().publish({description_.topicPrefix + "/camera_info", std::move(info)});
}

}  // namespace livgm::drivers::sim

namespace livgm::drivers {
namespace {

class SimCameraView final : public SimulatedView {
  public:
    SimCameraView(const core::CameraDescription& camera, std::shared_ptr<const sim::World> world)
        : camera_(camera, std::move(world)) {}
    std::shared_ptr<core::Image> render(const Eigen::Isometry3d& worldFromBody) const override {
        return camera_.renderAt(worldFromBody, core::Stamp{});
    }

  private:
    sim::SimCamera camera_;
};

}  // namespace

core::Result<std::unique_ptr<SimulatedView>> SimulatedView::create(const core::CameraDescription& camera,
                                                                   const core::WorldDescription& world) {
    auto made = sim::World::fromDescription(world, core::Stamp{});
    if (!made.isOk()) return made.status();
    return std::unique_ptr<SimulatedView>(std::make_unique<SimCameraView>(camera, std::move(made).value()));
}

}  // namespace livgm::drivers
