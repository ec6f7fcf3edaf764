// SPDX-License-Identifier: MIT
#include "fake_video_node.hpp"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "l515_formats.hpp"

namespace livgm::drivers::l515 {
namespace {

constexpr uint32_t kMaxBuffers = 32;  // uvcvideo's UVC_MAX_VIDEO_BUFFERS
constexpr uint32_t kBufferFlags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE;

void copyText(uint8_t* to, size_t size, const std::string& text) {
    std::memset(to, 0, size);
    std::memcpy(to, text.data(), std::min(size - 1, text.size()));
}

class FakeVideoHandle final : public VideoDevice {
  public:
    FakeVideoHandle(std::shared_ptr<FakeVideoNode> node, std::string path, uint64_t handle, uint64_t generation)
        : node_(std::move(node)), path_(std::move(path)), handle_(handle), generation_(generation) {}
    ~FakeVideoHandle() override { node_->close(handle_, generation_); }
    const std::string& path() const override { return path_; }
    int ioctl(unsigned long request, void* argument) override {
        return node_->ioctl(handle_, generation_, request, argument);
    }
    void* mmap(size_t length, int64_t offset, int& error) override {
        return node_->mmap(generation_, length, offset, error);
    }
    void munmap(void* address, size_t) override { node_->munmap(address); }
    short poll(short, int timeoutMs) override { return node_->poll(handle_, generation_, timeoutMs); }

  private:
    std::shared_ptr<FakeVideoNode> node_;
    const std::string path_;
    const uint64_t handle_, generation_;
};

}  // namespace

FakeVideoNodeSpec l515DepthNodeSpec(std::string path) {
    FakeVideoNodeSpec spec;
    spec.path = std::move(path);
    spec.formats = {{V4L2_PIX_FMT_Z16, "16-bit Depth", l515Sizes(StreamKind::Depth), 30},
                    {V4L2_PIX_FMT_GREY, "8-bit Greyscale", l515Sizes(StreamKind::Infrared), 30}};
    return spec;
}

FakeVideoNodeSpec l515ColorNodeSpec(std::string path) {
    FakeVideoNodeSpec spec;
    spec.path = std::move(path);
    spec.formats = {{V4L2_PIX_FMT_YUYV, "YUYV 4:2:2", l515Sizes(StreamKind::Color), 30}};
    return spec;
}

std::shared_ptr<FakeVideoNode> FakeVideoNode::create(FakeVideoNodeSpec spec) {
    return std::shared_ptr<FakeVideoNode>(new FakeVideoNode(std::move(spec)));
}

FakeVideoNode::FakeVideoNode(FakeVideoNodeSpec spec) : spec_(std::move(spec)) { resetLocked(); }

void FakeVideoNode::resetLocked() {
    v4l2_pix_format asked{};
    asked.pixelformat = spec_.formats.empty() ? 0 : spec_.formats[0].fourcc;
    format_ = tryFormatLocked(asked);
    intervalDenominator_ = spec_.formats.empty() ? 30 : spec_.formats[0].framesPerSecond;
    sequence_ = 0, firstFrame_ = true;
}

core::Result<std::unique_ptr<VideoDevice>> FakeVideoNode::open() {
    std::lock_guard lock(mutex_);
    if (!plugged_) {
        return core::Status(core::StatusCode::NotFound,
                            spec_.path + ": no such video node (" + errnoText(ENOENT) + "): is the camera plugged in?");
    }
    return std::unique_ptr<VideoDevice>(
        std::make_unique<FakeVideoHandle>(shared_from_this(), spec_.path, nextHandle_++, generation_));
}

v4l2_pix_format FakeVideoNode::tryFormatLocked(const v4l2_pix_format& asked) const {
    v4l2_pix_format pix{};
    if (spec_.formats.empty()) return pix;
    // An unknown pixel format becomes the default one; the size, the one whose overlap with the
    // asked size leaves the least area uncovered on either side (uvc_v4l2_try_format).
    const FakeVideoFormat* format = &spec_.formats[0];
    for (const auto& f : spec_.formats)
        if (f.fourcc == asked.pixelformat) format = &f;
    uint64_t best = UINT64_MAX;
    for (const auto& [w, h] : format->sizes) {
        const uint64_t overlap = uint64_t{std::min(w, asked.width)} * std::min(h, asked.height);
        const uint64_t d = uint64_t{w} * h + uint64_t{asked.width} * asked.height - 2 * overlap;
        if (d < best) best = d, pix.width = w, pix.height = h;
    }
    pix.pixelformat = format->fourcc;
    pix.field = V4L2_FIELD_NONE;
    pix.bytesperline = pix.width * bytesPerPixelOf(format->fourcc);
    pix.sizeimage = pix.bytesperline * pix.height;
    pix.colorspace = V4L2_COLORSPACE_SRGB;
    return pix;
}

bool FakeVideoNode::ownsOrClaims(uint64_t handle) {
    if (owner_ == 0) owner_ = handle;
    return owner_ == handle;
}

int FakeVideoNode::ioctl(uint64_t handle, uint64_t generation, unsigned long request, void* argument) {
    std::lock_guard lock(mutex_);
    if (!plugged_ || generation != generation_) return ENODEV;
    const auto captureOnly = [](uint32_t type) { return type == V4L2_BUF_TYPE_VIDEO_CAPTURE; };
    switch (request) {
        case VIDIOC_QUERYCAP: {
            auto& c = *static_cast<v4l2_capability*>(argument);
            std::memset(&c, 0, sizeof c);
            copyText(c.driver, sizeof c.driver, "uvcvideo");
            copyText(c.card, sizeof c.card, spec_.card);
            copyText(c.bus_info, sizeof c.bus_info, spec_.busInfo);
            c.version = (6u << 16) | (1u << 8);
            c.capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_META_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_DEVICE_CAPS;
            c.device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
            return 0;
        }
        case VIDIOC_ENUM_FMT: {
            auto& f = *static_cast<v4l2_fmtdesc*>(argument);
            if (!captureOnly(f.type) || f.index >= spec_.formats.size()) return EINVAL;
            const uint32_t index = f.index, type = f.type;
            std::memset(&f, 0, sizeof f);
            f.index = index, f.type = type;
            f.pixelformat = spec_.formats[index].fourcc;
            copyText(f.description, sizeof f.description, spec_.formats[index].description);
            return 0;
        }
        case VIDIOC_ENUM_FRAMESIZES: {
            auto& s = *static_cast<v4l2_frmsizeenum*>(argument);
            for (const auto& f : spec_.formats) {
                if (f.fourcc != s.pixel_format) continue;
                if (s.index >= f.sizes.size()) return EINVAL;
                s.type = V4L2_FRMSIZE_TYPE_DISCRETE;
                s.discrete.width = f.sizes[s.index].first, s.discrete.height = f.sizes[s.index].second;
                return 0;
            }
            return EINVAL;
        }
        case VIDIOC_G_FMT:
        case VIDIOC_TRY_FMT:
        case VIDIOC_S_FMT: {
            auto& f = *static_cast<v4l2_format*>(argument);
            if (!captureOnly(f.type)) return EINVAL;
            if (request == VIDIOC_G_FMT) {
                f.fmt.pix = format_;
                return 0;
            }
            const v4l2_pix_format chosen = tryFormatLocked(f.fmt.pix);
            if (request == VIDIOC_S_FMT) {
                if (!ownsOrClaims(handle) || !buffers_.empty()) return EBUSY;
                format_ = chosen;
                for (const auto& known : spec_.formats)
                    if (known.fourcc == chosen.pixelformat) intervalDenominator_ = known.framesPerSecond;
            }
            f.fmt.pix = chosen;
            return 0;
        }
        case VIDIOC_G_PARM:
        case VIDIOC_S_PARM: {
            auto& p = *static_cast<v4l2_streamparm*>(argument);
            if (!captureOnly(p.type)) return EINVAL;
            // Each of the L515's sizes has one interval, so any asked interval becomes that one.
            if (request == VIDIOC_S_PARM && (!ownsOrClaims(handle) || streaming_)) return EBUSY;
            std::memset(&p.parm, 0, sizeof p.parm);
            p.parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
            p.parm.capture.timeperframe.numerator = 1;
            p.parm.capture.timeperframe.denominator = intervalDenominator_;
            return 0;
        }
        case VIDIOC_REQBUFS: return requestBuffers(handle, *static_cast<v4l2_requestbuffers*>(argument));
        case VIDIOC_QUERYBUF: {
            auto& b = *static_cast<v4l2_buffer*>(argument);
            if (!captureOnly(b.type) || b.index >= buffers_.size()) return EINVAL;
            const Buffer& buffer = buffers_[b.index];
            b = buffer.info;
            b.flags &= ~(V4L2_BUF_FLAG_QUEUED | V4L2_BUF_FLAG_DONE);
            if (buffer.state == BufferState::Queued) b.flags |= V4L2_BUF_FLAG_QUEUED;
            if (buffer.state == BufferState::Done) b.flags |= V4L2_BUF_FLAG_DONE;
            return 0;
        }
        case VIDIOC_QBUF: return queue(handle, *static_cast<v4l2_buffer*>(argument));
        case VIDIOC_DQBUF: return dequeue(handle, *static_cast<v4l2_buffer*>(argument));
        case VIDIOC_STREAMON:
        case VIDIOC_STREAMOFF: {
            if (!captureOnly(*static_cast<const int*>(argument))) return EINVAL;
            if (!ownsOrClaims(handle)) return EBUSY;
            if (request == VIDIOC_STREAMOFF) {
                streamOffLocked();
                return 0;
            }
            if (buffers_.empty()) return EINVAL;
            if (!streaming_) streaming_ = true, firstFrame_ = true;
            return 0;
        }
        default: return ENOTTY;
    }
}

int FakeVideoNode::requestBuffers(uint64_t handle, v4l2_requestbuffers& request) {
    if (request.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || request.memory != V4L2_MEMORY_MMAP) return EINVAL;
    if (!ownsOrClaims(handle) || streaming_) return EBUSY;
    freeBuffersLocked();
    request.capabilities = V4L2_BUF_CAP_SUPPORTS_MMAP;
    if (request.count == 0) {
        owner_ = 0;  // freeing the buffers gives up the stream (uvc_dismiss_privileges)
        return 0;
    }
    request.count = std::min(request.count, kMaxBuffers);
    const size_t page = 4096, stride = (format_.sizeimage + page - 1) / page * page;
    for (uint32_t i = 0; i < request.count; ++i) {
        Buffer b;
        b.memory = std::make_shared<std::vector<uint8_t>>(format_.sizeimage);
        b.info.index = i;
        b.info.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        b.info.memory = V4L2_MEMORY_MMAP;
        b.info.length = format_.sizeimage;
        b.info.m.offset = static_cast<uint32_t>(i * stride);
        b.info.flags = kBufferFlags;
        b.info.field = V4L2_FIELD_NONE;
        buffers_.push_back(std::move(b));
    }
    return 0;
}

void FakeVideoNode::freeBuffersLocked() {
    buffers_.clear();
    queued_.clear(), doneList_.clear();
}

int FakeVideoNode::queue(uint64_t handle, v4l2_buffer& b) {
    if (b.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || b.memory != V4L2_MEMORY_MMAP || b.index >= buffers_.size()) return EINVAL;
    if (!ownsOrClaims(handle)) return EBUSY;
    Buffer& buffer = buffers_[b.index];
    if (buffer.state != BufferState::Dequeued) return EINVAL;  // already queued, or done and not dequeued
    buffer.state = BufferState::Queued;
    queued_.push_back(b.index);
    b.flags = (buffer.info.flags & ~(V4L2_BUF_FLAG_DONE | V4L2_BUF_FLAG_ERROR)) | V4L2_BUF_FLAG_QUEUED;
    return 0;
}

int FakeVideoNode::dequeue(uint64_t handle, v4l2_buffer& b) {
    if (b.type != V4L2_BUF_TYPE_VIDEO_CAPTURE || b.memory != V4L2_MEMORY_MMAP) return EINVAL;
    if (!ownsOrClaims(handle)) return EBUSY;
    if (!streaming_) return EINVAL;
    if (doneList_.empty()) return EAGAIN;
    const uint32_t index = doneList_.front();
    doneList_.pop_front();
    buffers_[index].state = BufferState::Dequeued;
    b = buffers_[index].info;
    return 0;
}

void FakeVideoNode::streamOffLocked() {
    streaming_ = false;
    for (auto& b : buffers_) b.state = BufferState::Dequeued;
    queued_.clear(), doneList_.clear();
    done_.notify_all();
}

void* FakeVideoNode::mmap(uint64_t generation, size_t length, int64_t offset, int& error) {
    std::lock_guard lock(mutex_);
    error = 0;
    if (!plugged_ || generation != generation_) {
        error = ENODEV;
        return nullptr;
    }
    for (auto& b : buffers_) {
        if (b.info.m.offset == offset && length <= b.info.length) {
            mappings_[b.memory->data()] = b.memory;
            return b.memory->data();
        }
    }
    error = EINVAL;
    return nullptr;
}

void FakeVideoNode::munmap(void* address) {
    std::lock_guard lock(mutex_);
    mappings_.erase(address);
}

short FakeVideoNode::poll(uint64_t, uint64_t generation, int timeoutMs) {
    std::unique_lock lock(mutex_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
    for (;;) {
        if (!plugged_ || generation != generation_) return POLLERR | POLLHUP | POLLPRI;
        // Nothing to wait for: no buffer queued and the queue not streaming (vb2_core_poll).
        if (!streaming_ && queued_.empty()) return POLLERR;
        if (!doneList_.empty()) return POLLIN | POLLRDNORM;
        if (done_.wait_until(lock, deadline) == std::cv_status::timeout) {
            if (!doneList_.empty()) return POLLIN | POLLRDNORM;
            return (!plugged_ || generation != generation_) ? short(POLLERR | POLLHUP | POLLPRI) : short(0);
        }
    }
}

void FakeVideoNode::close(uint64_t handle, uint64_t generation) {
    std::lock_guard lock(mutex_);
    if (generation != generation_ || owner_ != handle) return;
    // Closing the owning handle releases the queue (vb2_fop_release).
    streamOffLocked();
    freeBuffersLocked();
    owner_ = 0;
}

FakeVideoNode::Delivery FakeVideoNode::deliver(const uint8_t* bytes, size_t size, int64_t monotonicNs, bool corrupt) {
    std::lock_guard lock(mutex_);
    if (!plugged_) return Delivery::Unplugged;
    if (!streaming_) return Delivery::NotStreaming;
    // The sequence counts every frame, whether or not a buffer takes it (uvc_video_decode_start).
    sequence_ = firstFrame_ ? 0 : sequence_ + 1;
    firstFrame_ = false;
    if (queued_.empty()) {
        ++lost_;
        return Delivery::Lost;
    }
    const uint32_t index = queued_.front();
    queued_.pop_front();
    Buffer& b = buffers_[index];
    const size_t copied = std::min<size_t>(size, b.info.length);
    if (copied > 0) std::memcpy(b.memory->data(), bytes, copied);
    const bool broken = corrupt || size != format_.sizeimage;
    if (broken && !spec_.deliverErrorFrames) {
        queued_.push_front(index);  // requeued for the next frame (uvc_queue_buffer_requeue)
        ++lost_;
        return Delivery::Lost;
    }
    b.info.bytesused = static_cast<uint32_t>(copied);
    b.info.sequence = sequence_;
    b.info.timestamp.tv_sec = monotonicNs / 1'000'000'000;
    b.info.timestamp.tv_usec = (monotonicNs % 1'000'000'000) / 1000;
    b.info.flags = kBufferFlags | V4L2_BUF_FLAG_DONE | (broken ? V4L2_BUF_FLAG_ERROR : 0);
    b.state = BufferState::Done;
    doneList_.push_back(index);
    done_.notify_all();
    return Delivery::Delivered;
}

void FakeVideoNode::unplug() {
    std::lock_guard lock(mutex_);
    plugged_ = false;
    ++generation_;  // every open handle is now a handle on a device that is gone
    streaming_ = false;
    freeBuffersLocked();
    owner_ = 0;
    done_.notify_all();
}

void FakeVideoNode::replug() {
    std::lock_guard lock(mutex_);
    if (plugged_) return;
    plugged_ = true;
    resetLocked();
}

v4l2_pix_format FakeVideoNode::format() const {
    std::lock_guard lock(mutex_);
    return format_;
}

bool FakeVideoNode::streaming() const {
    std::lock_guard lock(mutex_);
    return streaming_;
}

uint64_t FakeVideoNode::framesLost() const {
    std::lock_guard lock(mutex_);
    return lost_;
}

}  // namespace livgm::drivers::l515
