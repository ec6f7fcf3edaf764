// SPDX-License-Identifier: MIT
// One clock read, in nanoseconds: the sync module reads CLOCK_REALTIME (rig time) and
// CLOCK_MONOTONIC (the kernel's GPIO event clock) side by side.
#pragma once

#include <cstdint>
#include <ctime>

namespace livgm::sync {

inline int64_t nowNs(clockid_t clock) {
    timespec ts{};
    clock_gettime(clock, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace livgm::sync
