// SPDX-License-Identifier: MIT
#include "sim_gige_camera.hpp"

#include <spdlog/spdlog.h>

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>

#include "../camera/pixel_format.hpp"
#include "sim_camera_genicam.hpp"
#include "livgm/drivers/simulated_camera.hpp"

namespace livgm::drivers::sim {
namespace {

// The fake camera's registers of the FrameStart trigger (TriggerSelector index 0) in its
// GenICam file, and the value its GV loop treats as the software trigger.
constexpr guint32 kTriggerModeRegister = 0x300;
constexpr guint32 kTriggerSourceRegister = 0x304;
constexpr guint32 kTriggerSoftwareRegister = 0x30c;
constexpr guint32 kFakeSoftwareSource = 1;
// How long before the fake's look the trigger is set: close to it, as the fake may act on a
// trigger it finds early (a 10 ms lead gave a frame 71 ms into a slot under load).
int64_t triggerLeadNs(int64_t periodNs) { return std::min<int64_t>(2'000'000, periodNs / 4); }

// How often the latch loop looks at the timestamp control register: often while the driver
// latches (its count is then at most this late), seldom while nobody does.
constexpr auto kLatchLookActive = std::chrono::microseconds(50);
constexpr auto kLatchLookIdle = std::chrono::milliseconds(1);
constexpr auto kLatchActiveFor = std::chrono::seconds(3);

}  // namespace

SimGigeCamera::SimGigeCamera(const core::CameraDescription& description,
                             std::shared_ptr<const World> world)
    : description_(description),
      name_(description.name + "-sim"),
      renderer_(description, std::move(world)) {}

SimGigeCamera::~SimGigeCamera() {
    (void)stop();
    stopLatch_ = true;
    if (latchLoop_.joinable()) latchLoop_.join();
    if (camera_) g_object_unref(camera_);
    if (!genicamFile_.empty()) std::remove(genicamFile_.c_str());
}

core::Status SimGigeCamera::configure(core::Bus&) {
    const auto& sim = description_.aravis.simulator;
    auto genicam = writeSimulatedCameraGenicam(sim.serial, description_.aravis.trigger == "line0");
    if (!genicam.isOk()) {
        state_ = DeviceState::Error;
        return core::Status(genicam.status().code(), name_ + ": " + genicam.status().message());
    }
    genicamFile_ = *genicam;
    camera_ = arv_gv_fake_camera_new_full(sim.ip.c_str(), sim.serial.c_str(), genicamFile_.c_str());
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
    if (!latchLoop_.joinable()) latchLoop_ = std::thread([this] { runLatch(); });
    spdlog::info("{}: simulated {}x{} camera serving GigE Vision on {} (serial {})", name_,
                 description_.width, description_.height, sim.ip, sim.serial);
    state_ = DeviceState::Configured;
    return core::Status::ok();
}

core::Status SimGigeCamera::start() {
    if (description_.aravis.trigger == "line0" && !triggerLine_.joinable()) {
        stopTriggers_ = false;
        triggerLine_ = std::thread([this] { runTriggerLine(); });
    }
    state_ = DeviceState::Running;
    return core::Status::ok();
}

core::Status SimGigeCamera::stop() {
    stopTriggers_ = true;
    if (line_) line_->rose.notify_all();
    if (triggerLine_.joinable()) triggerLine_.join();
    if (state_ == DeviceState::Running) state_ = DeviceState::Configured;
    return core::Status::ok();
}

// Aravis 0.8's fake looks for a software trigger once a period, on its own grid of the rig
// clock, which is the trigger's grid: a trigger set at the edge has just missed that look and is
// served at the next one. So this camera exposes one period after the edge that fires it, at the
// next edge's time, with its trigger set a little before the fake's look there; an edge that
// never comes (skipped, the service stopped) leaves a frame out.
bool SimGigeCamera::connectTriggerInput(core::ClockProvider& lines) {
    auto input = std::make_shared<LineInput>();
    const int64_t periodNs = triggerPeriodNs();
    // On the thread that drives the line: only note what the edge asks for.
    const auto onRise = [weak = std::weak_ptr<LineInput>(input), periodNs](core::Stamp rise) {
        const auto in = weak.lock();
        if (!in) return;
        const int64_t grid = (rise.nanoseconds() + periodNs / 2) / periodNs * periodNs;
        {
            std::lock_guard lock(in->mutex);
            in->pending.push_back(grid + periodNs - triggerLeadNs(periodNs));
        }
        in->rose.notify_one();
    };
    if (!lines.connectCameraTriggerInput(onRise)) return false;
    line_ = std::move(input);
    spdlog::info("{}: Line0 is the rig's trigger line (the sync service's fake chip)", name_);
    return true;
}

std::optional<int64_t> SimGigeCamera::nextTriggerAt() {
    if (line_) {
        std::unique_lock lock(line_->mutex);
        // In slices, so that stop() is not kept waiting for an edge that does not come.
        while (line_->pending.empty()) {
            if (stopTriggers_) return std::nullopt;
            line_->rose.wait_for(lock, std::chrono::milliseconds(50));
        }
        const int64_t at = line_->pending.front();
        line_->pending.pop_front();
        return at;
    }
    // The camera's own timer: the next edge on the rig clock's grid of the period
    // (CLOCK_REALTIME is rig time), the trigger set a little before the fake's look there:
    // set at the edge itself, it races the fake's loop and loses whole periods.
    while (!stopTriggers_) {
        const int64_t now = core::rigNow().nanoseconds();
        const int64_t periodNs = triggerPeriodNs(), lead = triggerLeadNs(periodNs);
        const int64_t set = ((now + lead) / periodNs + 1) * periodNs - lead;
        if (set - now <= 100'000'000) return set;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));  // a slow rate, in slices
    }
    return std::nullopt;
}

void SimGigeCamera::runTriggerLine() {
    ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(camera_);
    // A fixed seed: the same camera misses the same edges of a run.
    std::mt19937_64 random(0x5ca013);
    std::uniform_real_distribution<double> u(0, 1);
    while (const auto set = nextTriggerAt()) {
        const timespec at{static_cast<time_t>(*set / 1'000'000'000), static_cast<long>(*set % 1'000'000'000)};
        clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &at, nullptr);
        if (stopTriggers_) break;
        guint32 mode = 0, source = 0;
        arv_fake_camera_read_register(fake, kTriggerModeRegister, &mode);
        arv_fake_camera_read_register(fake, kTriggerSourceRegister, &source);
        // Only a camera the driver put on Line0 (renumbered onto the fake's software trigger)
        // and that is acquiring sees the line: an edge before the acquisition starts is lost,
        // as on a real camera, not kept for later.
        if (mode == 1 && source == kFakeSoftwareSource && arv_fake_camera_get_acquisition_status(fake) == 1) {
            if (u(random) < description_.aravis.simulator.missedTriggers) {
                ++missed_;  // the edge came and the camera did not expose: no frame, no frame id
                continue;
            }
            arv_fake_camera_write_register(fake, kTriggerSoftwareRegister, 1);
            ++edges_;
        }
    }
}

void SimGigeCamera::changeRegisterBehindTheDriver(uint32_t address, uint32_t value) {
    arv_fake_camera_write_register(arv_gv_fake_camera_get_fake_camera(camera_), address, value);
}

int64_t SimGigeCamera::deviceTimeNs(core::Stamp rig) const {
    const auto& clock = description_.aravis.simulator.clock;
    return clock.ideal() ? rig.nanoseconds() : clock.deviceNs((rig - powerOn_).count());
}

// The fake answers a write to the timestamp control register by storing it, and a read of the
// value register with whatever is there: this loop is the camera's latch. The count it latches
// is of the look that finds the write (late by up to one look), and so of a moment before the
// driver's read that returns it: inside the driver's round trip, as a real camera's latch is.
void SimGigeCamera::runLatch() {
    ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(camera_);
    auto lastLatch = std::chrono::steady_clock::now() - kLatchActiveFor;
    while (!stopLatch_) {
        guint32 control = 0;
        arv_fake_camera_read_register(fake, kTimestampControlRegister, &control);
        if (control & kTimestampControlLatch) {
            const auto ticks = static_cast<uint64_t>(deviceTimeNs(core::rigNow()));
            uint8_t bigEndian[8];
            for (int i = 0; i < 8; ++i) bigEndian[i] = static_cast<uint8_t>(ticks >> (56 - 8 * i));
            arv_fake_camera_write_memory(fake, kTimestampValueRegister, sizeof bigEndian, bigEndian);
            arv_fake_camera_write_register(fake, kTimestampControlRegister, 0);
            lastLatch = std::chrono::steady_clock::now();
            ++latches_;
        }
        const bool active = std::chrono::steady_clock::now() - lastLatch < kLatchActiveFor;
        std::this_thread::sleep_for(active ? std::chrono::nanoseconds(kLatchLookActive)
                                           : std::chrono::nanoseconds(kLatchLookIdle));
    }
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
    // The fake stamps the frame with its exposure in rig time; a camera with a clock of its own
    // sends that clock's time instead (the GVSP leader is built from the buffer after this).
    const auto stamp = core::Stamp::fromNanoseconds(static_cast<int64_t>(arv_buffer_get_timestamp(buffer)));
    arv_buffer_set_timestamp(buffer, static_cast<guint64>(camera->deviceTimeNs(stamp)));
    const auto image = camera->renderer_.render(stamp);
    std::memcpy(data, image->data.data(), std::min(size, image->data.size()));
    ++camera->frames_;
}

std::map<std::string, uint64_t> SimGigeCamera::counters() const {
    return {{"frames", frames_.load()}, {"unrenderable", unrenderable_.load()},
            {"trigger_edges", edges_.load()}, {"missed_triggers", missed_.load()},
            {"clock_latches", latches_.load()},
            {"clock_power_on_ns", static_cast<uint64_t>(powerOn_.nanoseconds())}};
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
