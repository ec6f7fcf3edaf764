// SPDX-License-Identifier: MIT
#include "frame_clock.hpp"

#include <algorithm>

namespace livgm::drivers::camera {

int64_t FrameClock::toRig(int64_t deviceNs, int64_t receivedNs) {
    if (deviceNs == 0) return receivedNs;
    const int64_t offset = receivedNs - deviceNs;
    // A device clock that jumped (a reset, or a camera that started again) is another clock.
    if (!offsets_.empty() && std::abs(offset - offsets_.back()) > 1'000'000'000) reset();
    offsets_.push_back(offset);
    if (offsets_.size() > window_) offsets_.pop_front();
    return deviceNs + *offsetNs();
}

void FrameClock::latch(int64_t deviceNs, int64_t hostNs) { latched_ = hostNs - deviceNs; }

void FrameClock::reset() {
    offsets_.clear();
    latched_.reset();
}

std::optional<int64_t> FrameClock::offsetNs() const {
    if (latched_) return latched_;
    if (offsets_.empty()) return std::nullopt;
    return *std::min_element(offsets_.begin(), offsets_.end());
}

}  // namespace livgm::drivers::camera
