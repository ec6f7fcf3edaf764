// SPDX-License-Identifier: MIT
#include "aravis_camera.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>

#include "livgm/drivers/camera_info.hpp"
#include "usb_link.hpp"

namespace livgm::drivers::camera {
namespace {

constexpr auto kStatusPeriod = std::chrono::seconds(1);
constexpr auto kRetryPeriod = std::chrono::seconds(1);  // looking for a lost camera
constexpr auto kPopTimeout = std::chrono::milliseconds(20);
// Latches of the device clock, about ten a second: the clock model keeps the least delayed pair
// of each second, and on a busy host most latches wait on the scheduler (0.02 to 0.6 ms seen).
// A latch is two small control transfers each way. They go just after a frame has come, while
// the camera is between frames: Aravis's fake serves control and stream from one loop, and
// latches that met its frame times threw frames 12-88 ms off their trigger (a real camera has
// no such coupling; the timing costs it nothing). A camera without frames is latched anyway.
constexpr auto kLatchPeriod = std::chrono::milliseconds(80);
constexpr auto kLatchWithoutFrames = std::chrono::seconds(1);

std::chrono::nanoseconds seconds(double s) {
    return std::chrono::nanoseconds(static_cast<int64_t>(s * 1e9));
}

// "Aravis Fake GV01" from what the camera says of itself.
std::string identityOf(ArvCamera* camera) {
    const auto text = [](const char* s) { return std::string(s ? s : "?"); };
    GError* error = nullptr;
    std::string vendor = text(arv_camera_get_vendor_name(camera, &error));
    takeError(error);
    std::string model = text(arv_camera_get_model_name(camera, &error));
    takeError(error);
    std::string serial = text(arv_camera_get_device_serial_number(camera, &error));
    takeError(error);
    return vendor + " " + model + " " + serial;
}

}  // namespace

AravisCamera::AravisCamera(const core::CameraDescription& description, std::shared_ptr<core::ClockModel> clock,
                           std::shared_ptr<core::ExposureMatcher> matcher)
    : description_(description), clock_(std::move(clock)),
      matcher_(description.aravis.trigger == "line0" ? std::move(matcher) : nullptr) {
    status_.triggerMode = description_.aravis.trigger;
    status_.temperatureC = std::nan("");
    if (description_.aravis.previewQuality > 0) {
        preview_.emplace(description_.aravis.previewQuality, description_.aravis.previewRateHz);
    }
}

AravisCamera::~AravisCamera() {
    (void)stop();
    close();
}

core::Status AravisCamera::configure(core::Bus& bus) {
    bus_ = &bus;
    const auto deadline = Clock::now() + seconds(description_.aravis.discoveryTimeoutS);
    core::Status opened = open();
    // A camera that is still booting or enumerating answers a moment later; a refused setting
    // does not get better by asking again.
    while (!opened.isOk() && opened.code() == core::StatusCode::Unavailable && Clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        opened = open();
    }
    if (!opened.isOk()) {
        if (opened.code() != core::StatusCode::Unavailable || description_.aravis.required) {
            state_ = DeviceState::Error;
            {
                std::lock_guard lock(statusMutex_);
                status_.lastError = opened.message();
            }
            return opened;
        }
        // Not required: the recording starts without it, and the driver keeps looking.
        spdlog::error("{}; recording without it, and looking for it once a second", opened.message());
        std::lock_guard lock(statusMutex_);
        status_.lastError = opened.message();
    }
    state_ = DeviceState::Configured;
    return core::Status::ok();
}

core::Status AravisCamera::open() {
    const std::string& wanted = description_.aravis.device;
    GError* error = nullptr;
    ArvCamera* camera = arv_camera_new(wanted.empty() ? nullptr : wanted.c_str(), &error);
    if (!camera) {
        const std::string why = takeError(error);
        resetIfStuckOnUsb();
        return core::Status(
            core::StatusCode::Unavailable,
            fmt::format("camera '{}': no camera {} answered ({}); check its cable and power, and "
                        "that `arv-tool-0.8{}` lists it",
                        name(), wanted.empty() ? "at all" : "'" + wanted + "'", why.empty() ? "none found" : why,
                        wanted.empty() ? "" : " -a " + wanted));
    }
    const std::string identity = identityOf(camera);
    if (wanted.empty()) spdlog::info("{}: no device named in the rig file; opened the first found: {}", name(), identity);
    auto applied = applySettings(camera, description_);
    if (!applied.isOk()) {
        g_object_unref(camera);
        return applied.status();
    }
    if (arv_camera_is_uv_device(camera)) checkUsbLink(camera, *applied);
    ArvStream* stream = arv_camera_create_stream(camera, nullptr, nullptr, &error);
    if (!stream) {
        g_object_unref(camera);
        return core::Status(core::StatusCode::Unavailable,
                            fmt::format("camera '{}': {} opened but gave no stream ({})", name(),
                                        identity, takeError(error)));
    }
    if (ARV_IS_GV_STREAM(stream)) {
        // Resend what the network lost, and a socket buffer as large as a frame.
        g_object_set(stream, "packet-resend", ARV_GV_STREAM_PACKET_RESEND_ALWAYS, "socket-buffer",
                     ARV_GV_STREAM_SOCKET_BUFFER_AUTO, nullptr);
    }
    // The fixed pool: every frame lands in one of these, and goes back once published.
    for (uint32_t i = 0; i < description_.aravis.buffers; ++i) {
        arv_stream_push_buffer(stream, arv_buffer_new_allocate(applied->payloadBytes));
    }
    controlLost_ = false;
    g_signal_connect(arv_camera_get_device(camera), "control-lost", G_CALLBACK(onControlLost), this);
    arv_camera_start_acquisition(camera, &error);
    if (error) {
        const std::string why = takeError(error);
        g_object_unref(stream);
        g_object_unref(camera);
        return core::Status(core::StatusCode::Unavailable,
                            fmt::format("camera '{}': {} refused to start acquisition ({})", name(), identity, why));
    }
    pixelFormat_ = arv_camera_get_pixel_format(camera, &error);
    takeError(error);
    camera_ = camera, stream_ = stream, applied_ = std::move(applied).value();
    // A camera found again may have restarted its clock and its frame ids.
    clock_->reset();
    findLatch();
    if (matcher_) matcher_->cameraRestarted();
    lastFrame_ = nextTrigger_ = Clock::now();
    streaming_ = true;
    std::string readBack;
    for (const auto& line : applied_.readBack) readBack += (readBack.empty() ? "" : "; ") + line;
    spdlog::info("{}: {} streaming: {}", name(), identity, readBack);
    {
        std::lock_guard lock(statusMutex_);
        status_.device = identity;
        status_.connected = true;
        if (everConnected_) ++status_.reconnects;
        status_.lastError.clear();
    }
    everConnected_ = true;
    return core::Status::ok();
}

void AravisCamera::findLatch() {
    latch_.reset();
    nextLatch_ = Clock::now();
    // On the rig clock (PTP, or the simulator) device times need no model to map them.
    if (description_.aravis.deviceClock != "free") return;
    std::string why;
    latch_ = TimestampLatch::find(camera_, why);
    if (latch_) {
        spdlog::info("{}: device clock followed by its timestamp latch ({})", name(), latch_->describe());
    } else {
        spdlog::info("{}: no timestamp latch ({}); device times are mapped by the frames' arrival, "
                     "late by the exposure, readout and transfer", name(), why);
    }
}

void AravisCamera::latchDeviceClock(Clock::time_point now) {
    const auto sample = latch_->sample(camera_);
    nextLatch_ = now + kLatchPeriod;
    if (!sample.isOk()) {
        if (latchFailures_++ == 0) spdlog::warn("{}: timestamp latch: {}", name(), sample.status().message());
        return;
    }
    ++latchSamples_;
    clock_->observe(sample->deviceNs, sample->rigTime);
}

void AravisCamera::checkUsbLink(ArvCamera* camera, const AppliedSettings& applied) {
    GError* error = nullptr;
    const char* serial = arv_camera_get_device_serial_number(camera, &error);
    takeError(error);
    const auto speed = serial ? usbSpeedOf(kHikrobotVendorId, serial) : std::nullopt;
    if (!speed) return;  // not a Hikrobot, or its udev permissions do not let us read it
    const LinkBudget budget = linkBudget(*speed, applied.width, applied.height,
                                         applied.format.bytesPerPixel, description_.rateHz);
    spdlog::info("{}: USB link: {} (about {:.0f} MB/s; the stream needs {:.1f} MB/s)", name(),
                 budget.link, budget.usableMBps, budget.neededMBps);
    if (!budget.enough) {
        spdlog::warn("{}: {}", name(), budget.advice);
        std::lock_guard lock(statusMutex_);
        status_.lastError = budget.advice;
    }
}

void AravisCamera::resetIfStuckOnUsb() {
    // A USB3 Vision camera that enumerates (libusb reads its serial) but that Aravis cannot
    // open is stuck: a reset re-enumerates it as a replug would, at most once a minute.
    const std::string& serial = description_.aravis.device;
    if (serial.empty() || !usbSpeedOf(kHikrobotVendorId, serial)) return;
    if (!resetLimiter_.mayReset(Clock::now())) return;
    const auto reset = resetUsbDevice(kHikrobotVendorId, serial);
    spdlog::warn("{}: camera {} is on the USB bus but does not answer: {}", name(), serial,
                 reset.isOk() ? "reset it (libusb_reset_device)" : reset.message());
}

void AravisCamera::onControlLost(ArvDevice*, gpointer self) {
    // Aravis calls this from its own heartbeat or USB thread: only a flag crosses over.
    static_cast<AravisCamera*>(self)->controlLost_ = true;
}

void AravisCamera::close(bool answers) {
    if (!camera_) return;
    readStreamStatistics();
    {
        std::lock_guard lock(statusMutex_);
        earlierCompleted_ = status_.completed, earlierFailures_ = status_.failures;
        earlierUnderruns_ = status_.underruns, earlierMissing_ = status_.missingPackets;
        earlierResent_ = status_.resentPackets, earlierMissingFrames_ = status_.missingFrames;
        earlierResendRequests_ = status_.resendRequests;
    }
    g_signal_handlers_disconnect_by_data(arv_camera_get_device(camera_), this);
    GError* error = nullptr;
    if (answers && !controlLost_) arv_camera_stop_acquisition(camera_, &error);
    takeError(error);
    g_object_unref(stream_);
    g_object_unref(camera_);
    stream_ = nullptr, camera_ = nullptr;
    streaming_ = false;
}

core::Status AravisCamera::start() {
    if (state_ != DeviceState::Configured) {
        return core::Status(core::StatusCode::Internal, name() + ": start() before configure()");
    }
    stopRequested_ = false;
    thread_ = std::thread([this] { run(); });
    state_ = DeviceState::Running;
    return core::Status::ok();
}

core::Status AravisCamera::stop() {
    stopRequested_ = true;
    if (thread_.joinable()) thread_.join();
    if (state_ == DeviceState::Running) state_ = DeviceState::Configured;
    return core::Status::ok();
}

void AravisCamera::run() {
    const auto period = seconds(1.0 / description_.rateHz);
    const bool softwareTrigger = description_.aravis.trigger == "software";
    publishStatus(true);
    while (!stopRequested_) {
        const auto now = Clock::now();
        if (!stream_) {
            if (now >= nextAttempt_) {
                nextAttempt_ = now + kRetryPeriod;
                if (const auto opened = open(); !opened.isOk()) {
                    std::lock_guard lock(statusMutex_);
                    status_.lastError = opened.message();
                } else {
                    publishStatus(true);
                }
            }
            publishStatus(false);
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            continue;
        }
        if (softwareTrigger && now >= nextTrigger_) {
            GError* error = nullptr;
            arv_camera_software_trigger(camera_, &error);
            if (error) spdlog::warn("{}: TriggerSoftware refused ({})", name(), takeError(error));
            // On the grid, skipping what a stall missed rather than firing a burst.
            nextTrigger_ += period;
            if (nextTrigger_ < now) nextTrigger_ = now + period;
        }
        bool framed = false;
        if (ArvBuffer* buffer = arv_stream_timeout_pop_buffer(
                stream_, static_cast<guint64>(std::chrono::duration_cast<std::chrono::microseconds>(kPopTimeout).count()))) {
            handle(buffer);
            arv_stream_push_buffer(stream_, buffer);
            framed = true;
        }
        if (latch_ && now >= nextLatch_ && (framed || now >= nextLatch_ + kLatchWithoutFrames)) {
            latchDeviceClock(Clock::now());
        }
        if (controlLost_) {
            lose("Aravis reports control of the camera lost");
        } else if (Clock::now() - lastFrame_ > seconds(description_.aravis.lostAfterS)) {
            lose(fmt::format("no frame for {:.1f} s", description_.aravis.lostAfterS));
        }
        publishStatus(false);
    }
    close();
    {
        std::lock_guard lock(statusMutex_);
        status_.connected = false;
    }
    publishStatus(true);
}

void AravisCamera::handle(ArvBuffer* buffer) {
    const ArvBufferStatus status = arv_buffer_get_status(buffer);
    lastFrame_ = Clock::now();  // a failed buffer is still a camera that answers
    if (status != ARV_BUFFER_STATUS_SUCCESS) {
        std::lock_guard lock(statusMutex_);
        switch (status) {
            case ARV_BUFFER_STATUS_TIMEOUT: ++status_.timeouts; break;
            case ARV_BUFFER_STATUS_MISSING_PACKETS: ++status_.missingPacketFrames; break;
            // Cleared: handed back unfilled (seen around a stream's start); counted with the
            // aborted ones, as neither holds a frame.
            case ARV_BUFFER_STATUS_CLEARED:
            case ARV_BUFFER_STATUS_ABORTED: ++status_.aborted; break;
            case ARV_BUFFER_STATUS_SIZE_MISMATCH: ++status_.sizeMismatches; break;
            default:
                ++status_.malformed;
                status_.lastError = fmt::format("a buffer with Aravis status {}", static_cast<int>(status));
                break;
        }
        return;
    }
    size_t size = 0;
    const void* data = arv_buffer_get_data(buffer, &size);
    const ArvBufferPayloadType payload = arv_buffer_get_payload_type(buffer);
    const bool image = payload == ARV_BUFFER_PAYLOAD_TYPE_IMAGE ||
                       payload == ARV_BUFFER_PAYLOAD_TYPE_EXTENDED_CHUNK_DATA;
    const uint32_t w = applied_.width, h = applied_.height;
    const size_t expected = static_cast<size_t>(w) * h * applied_.format.bytesPerPixel;
    std::string wrong;
    if (!image) {
        wrong = fmt::format("payload type {} is not an image", static_cast<int>(payload));
    } else if (arv_buffer_get_image_width(buffer) != static_cast<gint>(w) ||
               arv_buffer_get_image_height(buffer) != static_cast<gint>(h)) {
        wrong = fmt::format("a {}x{} frame where {}x{} was set", arv_buffer_get_image_width(buffer),
                            arv_buffer_get_image_height(buffer), w, h);
    } else if (!data || size < expected) {
        wrong = fmt::format("{} bytes where a {}x{} {} frame has {}", size, w, h, applied_.format.genicam, expected);
    } else if (arv_buffer_get_image_pixel_format(buffer) != pixelFormat_) {
        wrong = fmt::format("a frame in pixel format 0x{:08x} where {} (0x{:08x}) was set",
                            arv_buffer_get_image_pixel_format(buffer), applied_.format.genicam, pixelFormat_);
    }
    if (!wrong.empty()) {
        std::lock_guard lock(statusMutex_);
        if (status_.malformed++ == 0) spdlog::warn("{}: dropped {} (counted as malformed from now on)", name(), wrong);
        status_.lastError = wrong;
        return;
    }
    publish(buffer, data, expected);
}

void AravisCamera::publish(ArvBuffer* buffer, const void* data, size_t size) {
    const auto deviceNs = static_cast<int64_t>(arv_buffer_get_timestamp(buffer));
    // The system timestamp is when the first packet arrived, on CLOCK_REALTIME: rig time.
    const auto receivedNs = static_cast<int64_t>(arv_buffer_get_system_timestamp(buffer));
    auto image = std::make_shared<core::Image>();
    // A camera without a clock (device time 0) gets its receive time. Without a latch, the
    // arrival of its first packet is the pair: late by the exposure, readout and transfer.
    if (deviceNs != 0 && !latch_) clock_->observe(deviceNs, core::Stamp::fromNanoseconds(receivedNs));
    // Never later than its first packet: a frame exists before it is sent.
    const int64_t mapped =
        deviceNs != 0
            ? std::min(receivedNs, clock_->toRig(deviceNs).value_or(core::Stamp::fromNanoseconds(receivedNs)).nanoseconds())
            : receivedNs;
    // A camera on the rig clock (PTP, or the simulator) needs no mapping; the offset is still
    // followed, as the latency it is, for the status.
    const bool rigClock = description_.aravis.deviceClock == "rig" && deviceNs != 0;
    const auto frameId = static_cast<uint32_t>(arv_buffer_get_frame_id(buffer));
    core::ExposureStamp exposure{core::Stamp::fromNanoseconds(rigClock ? deviceNs : mapped), false, 0};
    // On the hardware trigger the frame takes the time of the edge that exposed it.
    if (matcher_) exposure = matcher_->match(frameId, exposure.stamp);
    image->header.stamp = exposure.stamp;
    // Received: when the whole frame is here and goes out (the first packet's time, Aravis's
    // system timestamp, stays in the status): logTime - publishTime is then the latency from
    // the stamp to publication.
    image->header.receiveTime = core::rigNow();
    image->header.frameId = description_.frameId;
    image->width = applied_.width;
    image->height = applied_.height;
    image->encoding = applied_.format.encoding;
    image->step = applied_.width * applied_.format.bytesPerPixel;
    const auto* bytes = static_cast<const uint8_t*>(data);
    image->data.assign(bytes, bytes + size);
    auto info = std::make_shared<core::CameraInfo>(cameraInfoOf(description_));
    info->header = image->header;
    auto raw = std::make_shared<core::FrameInfo>();
    raw->header = image->header;
    raw->frameId = frameId;
    raw->triggerMatched = exposure.matched;
    raw->triggerSequence = exposure.edgeSequence;
    raw->deviceTimeNs = deviceNs;
    raw->firstPacketTimeNs = receivedNs;
    raw->clockOffsetNs = image->header.stamp.nanoseconds() - deviceNs;
    {
        std::lock_guard lock(statusMutex_);
        ++status_.frames;
        status_.lastFrameId = static_cast<uint32_t>(arv_buffer_get_frame_id(buffer));
        status_.lastDeviceTimeNs = deviceNs;
        status_.lastReceiveTimeNs = receivedNs;
        status_.clockOffsetNs = clock_->estimate().offsetNs;
    }
    std::shared_ptr<core::CompressedImage> jpeg = preview_ ? preview_->maybeEncode(*image) : nullptr;
    bus_->publish({description_.topicPrefix + "/image_raw", std::move(image)});
    if (jpeg) bus_->publish({description_.topicPrefix + "/image/compressed", std::move(jpeg)});
    bus_->publish({description_.topicPrefix + "/camera_info", std::move(info)});
    bus_->publish({description_.topicPrefix + "/frame_info", std::move(raw)});
}

void AravisCamera::lose(const std::string& why) {
    spdlog::warn("{}: camera lost: {}; looking for it again once a second", name(), why);
    {
        std::lock_guard lock(statusMutex_);
        status_.connected = false;
        status_.lastError = "lost: " + why;
    }
    publishStatus(true);
    // A camera that is gone cannot be told to stop: letting go of it is all that is left.
    close(false);
    nextAttempt_ = Clock::now() + kRetryPeriod;
}

void AravisCamera::readStreamStatistics() {
    if (!stream_) return;
    guint64 completed = 0, failures = 0, underruns = 0;
    arv_stream_get_statistics(stream_, &completed, &failures, &underruns);
    guint64 resent = 0, missing = 0, missingFrames = 0, resendRequests = 0;
    if (ARV_IS_GV_STREAM(stream_)) {
        arv_gv_stream_get_statistics(ARV_GV_STREAM(stream_), &resent, &missing);
        missingFrames = arv_stream_get_info_uint64_by_name(stream_, "n_missing_frames");
        // What the driver asked for again: a camera that serves resends moves resent too
        // (Aravis 0.8's fake camera answers a resend request with nothing).
        resendRequests = arv_stream_get_info_uint64_by_name(stream_, "n_resend_requests");
    }
    std::lock_guard lock(statusMutex_);
    status_.completed = earlierCompleted_ + completed;
    status_.failures = earlierFailures_ + failures;
    status_.underruns = earlierUnderruns_ + underruns;
    status_.missingPackets = earlierMissing_ + missing;
    status_.resentPackets = earlierResent_ + resent;
    status_.missingFrames = earlierMissingFrames_ + missingFrames;
    status_.resendRequests = earlierResendRequests_ + resendRequests;
}

void AravisCamera::publishStatus(bool force) {
    const auto now = Clock::now();
    if (!force && now - lastStatus_ < kStatusPeriod) return;
    lastStatus_ = now;
    readStreamStatistics();
    double temperature = std::nan("");
    if (camera_ && arv_camera_is_feature_available(camera_, "DeviceTemperature", nullptr)) {
        GError* error = nullptr;
        temperature = arv_camera_get_float(camera_, "DeviceTemperature", &error);
        if (error) temperature = std::nan(""), takeError(error);
    }
    auto message = std::make_shared<core::CameraStatus>();
    {
        std::lock_guard lock(statusMutex_);
        status_.temperatureC = temperature;
        status_.header.stamp = status_.header.receiveTime = core::rigNow();
        status_.header.frameId = description_.frameId;
        *message = status_;
    }
    if (bus_) bus_->publish({description_.topicPrefix + "/status", std::move(message)});
}

core::CameraStatus AravisCamera::status() const {
    std::lock_guard lock(statusMutex_);
    return status_;
}

std::map<std::string, uint64_t> AravisCamera::counters() const {
    std::lock_guard lock(statusMutex_);
    return {{"frames", status_.frames},
            {"failed_buffers", core::failedBuffers(status_)},
            {"malformed", status_.malformed},
            {"underruns", status_.underruns},
            {"missing_frames", status_.missingFrames},  // frame ids that never arrived
            {"reconnects", status_.reconnects},
            {"clock_latches", latchSamples_.load()},  // pairs from the timestamp latch
            {"clock_latch_failures", latchFailures_.load()}};
}

std::string AravisCamera::lastError() const {
    std::lock_guard lock(statusMutex_);
    return status_.lastError;
}

}  // namespace livgm::drivers::camera
