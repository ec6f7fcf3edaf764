// SPDX-License-Identifier: MIT
// SimCamera: renders the analytic world through the rig file's pinhole + plumb-bob camera and
// delivers it as the Hikrobot does (bayer_rggb8 by default), with its CameraInfo.
#pragma once

#include <atomic>
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include "livgm/drivers/periodic_device.hpp"
#include "ray_tiles.hpp"
#include "world_types.hpp"

namespace livgm::drivers::sim {

class SimCamera final : public PeriodicDevice {
  public:
    SimCamera(const core::CameraDescription& description, std::shared_ptr<const World> world);
    std::map<std::string, uint64_t> counters() const override {
        return {{"frames", frames_.load()}};
    }

    core::CameraInfo cameraInfo() const;
    // The frame of `stamp` (the pose at mid-exposure, blurred over the exposure as the rig file
    // says), without publishing it: what the simulated GigE Vision camera serves.
    std::shared_ptr<core::Image> render(core::Stamp stamp) const;
    // The frame the camera would take with the body standing at `worldFromBody`: one instant,
    // every row at once, no blur (what a map's novel views are scored against).
    std::shared_ptr<core::Image> renderAt(const Eigen::Isometry3d& worldFromBody, core::Stamp stamp) const;

  private:
    void produce(core::Stamp stamp) override;
    // Renders bands of RayTiles::kSize rows of `image`, taking the next one from `nextBand`
    // until none is left. `fixed`, when given, replaces the walk's poses (see renderAt).
    void renderBands(core::Stamp stamp, const Eigen::Isometry3d* fixed, core::Image& image,
                     std::atomic<uint32_t>& nextBand) const;
    std::shared_ptr<core::Image> renderImage(core::Stamp stamp, const Eigen::Isometry3d* fixed) const;

    core::CameraDescription description_;
    std::shared_ptr<const World> world_;
    Eigen::Isometry3d bodyFromCamera_;
    // One ray per pixel in the camera body frame, undistorted once here rather than per frame.
    std::vector<Eigen::Vector3d> rays_;
    std::unique_ptr<RayTiles> tiles_;  // of rays_
    std::atomic<uint64_t> frames_{0};
    // The next grid point's frame, rendering while the other devices make their samples: the
    // main thread of `livgm sim world` would otherwise leave the second core idle between
    // frames. Declared last, so it is finished before the members it reads go.
    struct NextFrame {
        core::Stamp stamp;
        std::future<std::shared_ptr<core::Image>> image;
    };
    std::optional<NextFrame> next_;
};

}  // namespace livgm::drivers::sim
