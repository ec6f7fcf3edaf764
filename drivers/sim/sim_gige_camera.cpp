// SPDX-License-Identifier: MIT
#include "sim_gige_camera.hpp"

#include <spdlog/spdlog.h>

#include <cstring>

#include "../camera/pixel_format.hpp"
#include "livgm/drivers/simulated_camera.hpp"

namespace livgm::drivers::sim {

SimGigeCamera::SimGigeCamera(const core::CameraDescription& description,
                             std::shared_ptr<const World> world)
    : description_(description),
      name_(description.name + "-sim"),
      renderer_(description, std::move(world)) {}

SimGigeCamera::~SimGigeCamera() {
    if (camera_) g_object_unref(camera_);
}

core::Status SimGigeCamera::configure(core::Bus&) {
    const auto& sim = description_.aravis.simulator;
    camera_ = arv_gv_fake_camera_new_full(sim.ip.c_str(), sim.serial.c_str(), nullptr);
    if (!camera_ || !arv_gv_fake_camera_is_running(camera_)) {
        if (camera_) g_object_unref(camera_), camera_ = nullptr;
        state_ = DeviceState::Error;
        return core::Status(core::StatusCode::Unavailable,
                            name_ + ": cannot serve GigE Vision on " + sim.ip +
                                ":3956 (is another camera or simulator using it?)");
    }
    ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(camera_);
    arv_fake_camera_set_fill_pattern(fake, &SimGigeCamera::fill, this);
    // The fake's frame period when a trigger mode is on and nothing else sets it.
    arv_fake_camera_set_trigger_frequency(fake, description_.rateHz);
    spdlog::info("{}: simulated {}x{} camera serving GigE Vision on {} (serial {})", name_,
                 description_.width, description_.height, sim.ip, sim.serial);
    state_ = DeviceState::Configured;
    return core::Status::ok();
}

core::Status SimGigeCamera::start() {
    state_ = DeviceState::Running;
    return core::Status::ok();
}

core::Status SimGigeCamera::stop() {
    if (state_ == DeviceState::Running) state_ = DeviceState::Configured;
    return core::Status::ok();
}

// On the fake's own thread, once the buffer has its size, format and timestamp.
void SimGigeCamera::fill(ArvBuffer* buffer, void* self, guint32, guint32, ArvPixelFormat format) {
    auto* camera = static_cast<SimGigeCamera*>(self);
    const auto& d = camera->description_;
    // The fake hands us its own buffer to fill (the const is the getter's, not the memory's).
    // Its received size is still 0 here; the fake has checked that the buffer holds a frame
    // of the size and format its registers say.
    auto* data = static_cast<uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, nullptr)));
    const auto wanted = drivers::camera::pixelFormatForEncoding(d.encoding);
    const auto bytesPerPixel = ARV_PIXEL_FORMAT_BIT_PER_PIXEL(format) / 8;
    const size_t size = static_cast<size_t>(arv_buffer_get_image_width(buffer)) *
                        static_cast<size_t>(arv_buffer_get_image_height(buffer)) * bytesPerPixel;
    const bool drawable =
        wanted && format == wanted->pfnc &&
        arv_buffer_get_image_width(buffer) == static_cast<gint>(d.width) &&
        arv_buffer_get_image_height(buffer) == static_cast<gint>(d.height);
    if (!drawable) {
        // The driver asked for a size or format other than the rig file's: grey, counted.
        if (camera->unrenderable_++ == 0) {
            spdlog::warn("{}: asked for a frame other than the rig file's {}x{} {}; serving grey",
                         camera->name_, d.width, d.height, d.encoding);
        }
        std::memset(data, 128, size);
        return;
    }
    const auto stamp = core::Stamp::fromNanoseconds(static_cast<int64_t>(arv_buffer_get_timestamp(buffer)));
    const auto image = camera->renderer_.render(stamp);
    std::memcpy(data, image->data.data(), std::min(size, image->data.size()));
    ++camera->frames_;
}

std::map<std::string, uint64_t> SimGigeCamera::counters() const {
    return {{"frames", frames_.load()}, {"unrenderable", unrenderable_.load()}};
}

}  // namespace livgm::drivers::sim

namespace livgm::drivers {

core::Result<std::unique_ptr<Device>> createSimulatedGigeCamera(const core::CameraDescription& camera,
                                                               const core::WorldDescription& world,
                                                               core::Stamp worldOrigin) {
    if (!camera::pixelFormatForEncoding(camera.encoding)) {
        return core::Status(core::StatusCode::InvalidInput,
                            "a GigE Vision camera delivers bayer_rggb8, mono8 or rgb8, not " + camera.encoding);
    }
    auto made = sim::World::fromDescription(world, worldOrigin);
    if (!made.isOk()) return made.status();
    return std::unique_ptr<Device>(std::make_unique<sim::SimGigeCamera>(camera, std::move(made).value()));
}

}  // namespace livgm::drivers
