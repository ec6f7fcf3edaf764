// SPDX-License-Identifier: MIT
#include "livgm/sync/edge_capture.hpp"
#include "livgm/core/stamp.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <ctime>


#include <spdlog/spdlog.h>

namespace livgm::sync {
EdgeCapture::EdgeCapture(std::vector<CaptureSpec> specs, GpioChip& chip, std::shared_ptr<core::ClockModel> eventClock,
                         Publish publish, int kernelClock)
    : specs_(std::move(specs)), chip_(chip), eventClock_(std::move(eventClock)), publish_(std::move(publish)),
      kernelClock_(kernelClock) {}

EdgeCapture::~EdgeCapture() {
    stop();
    if (wakeFd_ >= 0) close(wakeFd_);
}

core::Status EdgeCapture::start() {
    watched_.clear();
    for (const auto& spec : specs_) {
        auto events = chip_.requestEvents(spec.offset, spec.edges, "livgm-" + spec.line);
        if (!events.isOk()) return core::Status(events.status().code(), spec.line + ": " + events.status().message());
        watched_.push_back({spec, std::move(events).value()});
    }
    if (watched_.empty()) return core::Status::ok();
    if (wakeFd_ < 0) wakeFd_ = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    observeClocks();
    stop_ = false;
    thread_ = std::thread([this] { run(); });
    return core::Status::ok();
}

void EdgeCapture::stop() {
    stop_ = true;
    if (wakeFd_ >= 0) {
        const uint64_t one = 1;
        [[maybe_unused]] auto n = write(wakeFd_, &one, sizeof one);
    }
    if (thread_.joinable()) thread_.join();
}

std::string EdgeCapture::lastError() const {
    std::lock_guard lock(mutex_);
    return lastError_;
}

void EdgeCapture::observeClocks() {
    if (kernelClock_ == CLOCK_REALTIME) return;  // a kernel before 5.7 stamps in rig time already
    // The realtime read after the monotonic one is late, never early: the model's kind of pair.
    const int64_t kernel = core::clockNowNs(kernelClock_);
    const int64_t rig = core::clockNowNs(CLOCK_REALTIME);
    eventClock_->observe(kernel, core::Stamp::fromNanoseconds(rig));
}

void EdgeCapture::run() {
    std::vector<pollfd> fds;
    for (const auto& w : watched_) fds.push_back({w.events->fd(), POLLIN, 0});
    fds.push_back({wakeFd_, POLLIN, 0});
    int64_t lastPair = core::clockNowNs(CLOCK_MONOTONIC);
    while (!stop_) {
        const int rc = poll(fds.data(), fds.size(), 100);
        if (core::clockNowNs(CLOCK_MONOTONIC) - lastPair >= 100'000'000) observeClocks(), lastPair = core::clockNowNs(CLOCK_MONOTONIC);
        if (rc <= 0) continue;
        for (size_t i = 0; i < watched_.size(); ++i) {
            if (!(fds[i].revents & POLLIN)) continue;
            auto events = readLineEvents(fds[i].fd);
            if (!events.isOk()) {
                std::lock_guard lock(mutex_);
                if (lastError_.empty()) spdlog::warn("sync: {}: {}", watched_[i].spec.line, events.status().message());
                lastError_ = watched_[i].spec.line + ": " + events.status().message();
                continue;
            }
            for (const auto& e : events.value()) publishEvent(watched_[i], e);
        }
    }
}

void EdgeCapture::publishEvent(Watched& w, const LineEvent& e) {
    core::TriggerEvent event;
    const auto rig = kernelClock_ == CLOCK_REALTIME ? std::optional(core::Stamp::fromNanoseconds(e.kernelNs))
                                                    : eventClock_->toRig(e.kernelNs);
    event.header.stamp = rig.value_or(core::rigNow());
    event.header.receiveTime = core::rigNow();
    event.header.frameId = w.spec.line;
    event.line = w.spec.line;
    event.edge = static_cast<uint8_t>(e.edge);
    event.sequence = e.edge == Edge::Rising ? ++w.rising : ++w.falling;
    event.rawTimeNs = e.kernelNs;
    event.generated = false;
    ++captured_;
    publish_(event);
}

}  // namespace livgm::sync
