// SPDX-License-Identifier: MIT
#include "l515_stream.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "livgm/drivers/camera_info.hpp"

namespace livgm::drivers::l515 {

using core::Status;
using core::StatusCode;

namespace {

constexpr auto kReopenPeriod = std::chrono::seconds(1);
constexpr auto kClockPairPeriod = std::chrono::milliseconds(100);

std::string ioctlFailure(const VideoDevice& node, const char* call, int error) {
    std::string hint;
    if (error == EBUSY) hint = ": another program streams from this node (check `fuser " + node.path() + "`)";
    if (error == ENODEV) hint = ": the camera is gone (unplugged or reset)";
    return node.path() + ": " + call + " failed: " + errnoText(error) + hint;
}

}  // namespace

L515Stream::L515Stream(const core::CameraDescription& description, StreamNodeOpener open,
                       std::shared_ptr<core::ClockModel> clock)
    : StatusThreadDevice(description.topicPrefix + "/status"),
      description_(description),
      kind_(streamKindOf(description.encoding).value_or(StreamKind::Depth)),
      open_(std::move(open)),
      clock_(std::move(clock)),
      images_(description.l515.buffers + 4, [](core::Image& image) { image.data.clear(); }) {
    status_.header.frameId = description.frameId;
    status_.triggerMode = "free";
    status_.temperatureC = NAN;
}

L515Stream::~L515Stream() {
    (void)stop();
    closeStream();
}

Status L515Stream::openStream() {
    auto opened = open_();
    if (!opened.isOk()) return opened.status();
    node_ = std::move(opened).value();
    v4l2_capability caps{};
    node_->ioctl(VIDIOC_QUERYCAP, &caps);
    const std::string card(reinterpret_cast<const char*>(caps.card)),
        busInfo(reinterpret_cast<const char*>(caps.bus_info));
    for (auto step : {&L515Stream::setMode, &L515Stream::mapBuffers, &L515Stream::startStreaming}) {
        if (auto s = (this->*step)(); !s.isOk()) {
            closeStream();
            return s;
        }
    }
    std::lock_guard lock(statusMutex_);
    status_.device = card + " " + toString(kind_) + " on " + node_->path() + " (" + busInfo + ")";
    return Status::ok();
}

Status L515Stream::setMode() {
    const uint32_t fourcc = fourccOf(kind_);
    v4l2_format f{};
    f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    f.fmt.pix.width = description_.width, f.fmt.pix.height = description_.height;
    f.fmt.pix.pixelformat = fourcc;
    f.fmt.pix.field = V4L2_FIELD_NONE;
    if (const int e = node_->ioctl(VIDIOC_S_FMT, &f); e != 0) return Status(StatusCode::IoError, ioctlFailure(*node_, "VIDIOC_S_FMT", e));
    // The kernel answers with what it chose; a different size or format is the rig file's
    // mistake (or another camera), never something to stream quietly.
    const auto& got = f.fmt.pix;
    if (got.pixelformat != fourcc || got.width != description_.width || got.height != description_.height) {
        return Status(StatusCode::InvalidInput,
                      node_->path() + ": asked " + fourccText(fourcc) + " " + std::to_string(description_.width) + "x" +
                          std::to_string(description_.height) + ", the kernel chose " + fourccText(got.pixelformat) +
                          " " + std::to_string(got.width) + "x" + std::to_string(got.height) +
                          ": set width and height to a mode the camera has (`v4l2-ctl -d " + node_->path() +
                          " --list-formats-ext`)");
    }
    if (got.bytesperline < got.width * bytesPerPixelOf(fourcc) || got.sizeimage < got.bytesperline * got.height) {
        return Status(StatusCode::Corrupt, node_->path() + ": the kernel gave a line of " +
                                               std::to_string(got.bytesperline) + " bytes and a frame of " +
                                               std::to_string(got.sizeimage) + " for " + std::to_string(got.width) +
                                               "x" + std::to_string(got.height));
    }
    format_ = got;
    // S_PARM after S_FMT: a format change resets the interval.
    v4l2_streamparm p{};
    p.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    p.parm.capture.timeperframe.numerator = 1;
    p.parm.capture.timeperframe.denominator = static_cast<uint32_t>(std::lround(description_.rateHz));
    if (const int e = node_->ioctl(VIDIOC_S_PARM, &p); e != 0) return Status(StatusCode::IoError, ioctlFailure(*node_, "VIDIOC_S_PARM", e));
    const auto& interval = p.parm.capture.timeperframe;
    if (!(p.parm.capture.capability & V4L2_CAP_TIMEPERFRAME)) {
        spdlog::warn("{}: {} does not take a frame interval; it streams at its own rate", name(), node_->path());
    } else if (interval.numerator == 0 ||
               std::abs(double(interval.denominator) / interval.numerator - description_.rateHz) > 0.01) {
        return Status(StatusCode::InvalidInput, node_->path() + ": asked " + std::to_string(description_.rateHz) +
                                                    " frames/s, the kernel chose " + std::to_string(interval.denominator) +
                                                    "/" + std::to_string(interval.numerator));
    }
    return Status::ok();
}

Status L515Stream::mapBuffers() {
    v4l2_requestbuffers request{};
    request.count = description_.l515.buffers;
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    if (const int e = node_->ioctl(VIDIOC_REQBUFS, &request); e != 0) return Status(StatusCode::IoError, ioctlFailure(*node_, "VIDIOC_REQBUFS", e));
    if (request.count < 2) {
        return Status(StatusCode::Unavailable, node_->path() + ": the kernel gave " + std::to_string(request.count) +
                                                   " buffers; streaming needs at least 2");
    }
    for (uint32_t i = 0; i < request.count; ++i) {
        v4l2_buffer b{};
        b.index = i, b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, b.memory = V4L2_MEMORY_MMAP;
        if (const int e = node_->ioctl(VIDIOC_QUERYBUF, &b); e != 0) return Status(StatusCode::IoError, ioctlFailure(*node_, "VIDIOC_QUERYBUF", e));
        int error = 0;
        void* address = node_->mmap(b.length, b.m.offset, error);
        if (!address) return Status(StatusCode::IoError, ioctlFailure(*node_, "mmap", error));
        buffers_.push_back({address, b.length});
    }
    return Status::ok();
}

Status L515Stream::startStreaming() {
    for (uint32_t i = 0; i < buffers_.size(); ++i) {
        v4l2_buffer b{};
        b.index = i, b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, b.memory = V4L2_MEMORY_MMAP;
        if (const int e = node_->ioctl(VIDIOC_QBUF, &b); e != 0) return Status(StatusCode::IoError, ioctlFailure(*node_, "VIDIOC_QBUF", e));
    }
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (const int e = node_->ioctl(VIDIOC_STREAMON, &type); e != 0) return Status(StatusCode::IoError, ioctlFailure(*node_, "VIDIOC_STREAMON", e));
    streaming_ = true;
    sequence_.reset();
    observeClocks();
    return Status::ok();
}

void L515Stream::closeStream() {
    if (!node_) return;
    if (streaming_) {
        int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        node_->ioctl(VIDIOC_STREAMOFF, &type);  // ENODEV after an unplug: nothing left to stop
    }
    for (const auto& b : buffers_) node_->munmap(b.address, b.length);
    buffers_.clear();
    streaming_ = false;
    node_.reset();
}

Status L515Stream::configure(core::Bus& bus) {
    bus_ = &bus;
    if (auto s = openStream(); !s.isOk()) return Status(s.code(), "camera '" + name() + "': " + s.message());
    spdlog::info("{}: {} {}x{} {} at {} Hz, {} buffers", name(), toString(kind_), format_.width, format_.height,
                 fourccText(format_.pixelformat), description_.rateHz, buffers_.size());
    state_ = DeviceState::Configured;
    return Status::ok();
}

void L515Stream::beforeRun() {
    lastFrame_ = std::chrono::steady_clock::now();
    std::lock_guard lock(statusMutex_);
    status_.connected = node_ != nullptr;
}

void L515Stream::observeClocks() {
    // The realtime read after the monotonic one is late, never early: the model's kind of pair.
    const int64_t monotonic = core::clockNowNs(CLOCK_MONOTONIC);
    clock_->observe(monotonic, core::Stamp::fromNanoseconds(core::clockNowNs(CLOCK_REALTIME)));
    lastClockPair_ = std::chrono::steady_clock::now();
}

void L515Stream::run() {
    const auto silence = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(description_.l515.lostAfterS));
    publishStatus(true);
    while (!stop_) {
        const auto now = std::chrono::steady_clock::now();
        if (!node_) {
            if (now >= nextOpen_) {
                nextOpen_ = now + kReopenPeriod;
                if (auto s = openStream(); s.isOk()) {
                    spdlog::info("{}: {} is back", name(), node_->path());
                    lastFrame_ = now;
                    {
                        std::lock_guard lock(statusMutex_);
                        status_.connected = true;
                        ++status_.reconnects;
                    }
                    publishStatus(true);
                } else {
                    lose(s.message());
                }
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            publishStatus(false);
            continue;
        }
        if (now - lastClockPair_ >= kClockPairPeriod) observeClocks();
        const short revents = node_->poll(POLLIN, 20);
        if (revents & (POLLERR | POLLHUP)) {
            // POLLERR on a streaming node: gone (ENODEV on the next call) or in error.
            v4l2_capability caps{};
            const int e = node_->ioctl(VIDIOC_QUERYCAP, &caps);
            lose(e == ENODEV ? node_->path() + " vanished (unplugged, or the camera reset): check the USB cable"
                             : node_->path() + " reported an error on poll");
            closeStream();
            nextOpen_ = std::chrono::steady_clock::now() + kReopenPeriod;
            continue;
        }
        if ((revents & POLLIN) && !drain()) {
            closeStream();
            nextOpen_ = std::chrono::steady_clock::now() + kReopenPeriod;
            continue;
        }
        if (std::chrono::steady_clock::now() - lastFrame_ > silence) {
            // A stream that stops (the L515 is known to after a day or two) is reopened.
            lose("no frame for " +
                 std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(silence).count()) +
                 " ms: reopening " + node_->path());
            closeStream();
            nextOpen_ = std::chrono::steady_clock::now();
            continue;
        }
        publishStatus(false);
        threadCpuNs_ = static_cast<uint64_t>(core::clockNowNs(CLOCK_THREAD_CPUTIME_ID));
    }
}

bool L515Stream::drain() {
    for (;;) {
        v4l2_buffer b{};
        b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, b.memory = V4L2_MEMORY_MMAP;
        const int e = node_->ioctl(VIDIOC_DQBUF, &b);
        if (e == EAGAIN) return true;
        if (e != 0) {
            lose(ioctlFailure(*node_, "VIDIOC_DQBUF", e));
            return false;
        }
        if (b.index < buffers_.size()) onBuffer(b);
        v4l2_buffer back{};
        back.index = b.index, back.type = V4L2_BUF_TYPE_VIDEO_CAPTURE, back.memory = V4L2_MEMORY_MMAP;
        if (const int q = node_->ioctl(VIDIOC_QBUF, &back); q != 0) {
            lose(ioctlFailure(*node_, "VIDIOC_QBUF", q));
            return false;
        }
    }
}

void L515Stream::onBuffer(const v4l2_buffer& b) {
    lastFrame_ = std::chrono::steady_clock::now();
    const BufferVerdict verdict = inspectBuffer(b, format_.sizeimage, sequence_);
    {
        std::lock_guard lock(statusMutex_);
        ++status_.completed;
        status_.missingFrames += verdict.lostBefore;
        status_.lastFrameId = b.sequence;
        status_.lastDeviceTimeNs = verdict.timestampNs;
        status_.lastReceiveTimeNs = core::rigNow().nanoseconds();
        // The kernel's error flag (a broken payload, a wrong length) counts with the failed
        // buffers of the other cameras, as aborted; a short one is malformed.
        if (verdict.kind == BufferKind::ErrorFlagged) ++status_.failures, ++status_.aborted, status_.lastError = node_->path() + ": a frame flagged broken by the kernel (V4L2_BUF_FLAG_ERROR)";
        if (verdict.kind == BufferKind::Short) ++status_.malformed, status_.lastError = node_->path() + ": a short frame (" + std::to_string(b.bytesused) + " of " + std::to_string(format_.sizeimage) + " bytes)";
    }
    if (verdict.lostBefore > 0) spdlog::debug("{}: {} frames lost before sequence {}", name(), verdict.lostBefore, b.sequence);
    if (verdict.kind == BufferKind::Good) publishFrame(b, verdict);
}

void L515Stream::publishFrame(const v4l2_buffer& b, const BufferVerdict& verdict) {
    const core::Stamp received = core::rigNow();
    core::Stamp stamp = received;
    if (verdict.monotonic) {
        stamp = clock_->toRig(verdict.timestampNs).value_or(received);
    } else if (!warnedUnstamped_) {
        warnedUnstamped_ = true;
        spdlog::warn("{}: {} gives no CLOCK_MONOTONIC buffer times; frames take their dequeue time", name(), node_->path());
    }
    // The stamp is the frame's middle row: the buffer's time is its start (SOE, uvcvideo's) or
    // its end (EOF).
    const core::Duration toMiddle = halfReadout(description_);
    stamp = verdict.startOfFrame ? stamp + toMiddle : stamp - toMiddle;

    auto image = images_.acquire();
    image->header.stamp = stamp;
    image->header.receiveTime = received;
    image->header.frameId = description_.frameId;
    image->width = format_.width;
    image->height = format_.height;
    const auto* raw = static_cast<const uint8_t*>(buffers_[b.index].address);
    const uint32_t w = format_.width, h = format_.height;
    switch (kind_) {
        case StreamKind::Depth: {
            image->encoding = "16UC1";
            image->step = w * 2;
            image->data.resize(size_t{image->step} * h);
            // mmap'd buffers are page aligned and a Z16 line has an even length: 16-bit reads.
            for (uint32_t v = 0; v < h; ++v) {
                quarterMillimetresToMillimetres(reinterpret_cast<const uint16_t*>(raw + size_t{v} * format_.bytesperline),
                                                reinterpret_cast<uint16_t*>(image->data.data() + size_t{v} * image->step), w);
            }
            break;
        }
        case StreamKind::Color: {
            image->encoding = "rgb8";
            image->step = w * 3;
            image->data.resize(size_t{image->step} * h);
            const cv::Mat yuyv(static_cast<int>(h), static_cast<int>(w), CV_8UC2, const_cast<uint8_t*>(raw), format_.bytesperline);
            cv::Mat rgb(static_cast<int>(h), static_cast<int>(w), CV_8UC3, image->data.data(), image->step);
            cv::cvtColor(yuyv, rgb, cv::COLOR_YUV2RGB_YUYV);
            break;
        }
        case StreamKind::Infrared: {
            image->encoding = "mono8";
            image->step = w;
            image->data.resize(size_t{w} * h);
            for (uint32_t v = 0; v < h; ++v) std::memcpy(image->data.data() + size_t{v} * w, raw + size_t{v} * format_.bytesperline, w);
            break;
        }
    }
    auto info = std::make_shared<core::CameraInfo>(cameraInfoOf(description_));
    info->header = image->header;
    {
        std::lock_guard lock(statusMutex_);
        ++status_.frames;
        status_.clockOffsetNs = stamp.nanoseconds() - verdict.timestampNs;
    }
    bus_->publish({description_.topicPrefix + "/image_raw", std::move(image)});
    bus_->publish({description_.topicPrefix + "/camera_info", std::move(info)});
}

void L515Stream::lose(const std::string& why) {
    {
        // A loss is the step from connected to not; a reopen that fails the same way again is
        // nothing new.
        std::lock_guard lock(statusMutex_);
        // "lost: " is what `livgm log info` reads as a camera loss.
        if (!status_.connected && status_.lastError == "lost: " + why) return;
        status_.connected = false;
        status_.lastError = "lost: " + why;
    }
    spdlog::warn("{}: lost: {}", name(), why);
    publishStatus(true);
}

std::map<std::string, uint64_t> L515Stream::counters() const {
    const core::CameraStatus s = status();
    return {{"frames", s.frames},         {"buffers", s.completed},      {"error_frames", s.failures},
            {"short_frames", s.malformed}, {"lost_frames", s.missingFrames}, {"reconnects", s.reconnects},
            {"thread_cpu_ms", threadCpuNs_.load() / 1'000'000}};
}

std::string L515Stream::lastError() const { return status().lastError; }

}  // namespace livgm::drivers::l515
