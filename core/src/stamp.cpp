// SPDX-License-Identifier: MIT
#include "livgm/core/stamp.hpp"

#include <time.h>

namespace livgm::core {

int64_t clockNowNs(clockid_t clock) {
    timespec ts{};
    clock_gettime(clock, &ts);
    return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

Stamp rigNow() { return Stamp::fromNanoseconds(clockNowNs(CLOCK_REALTIME)); }

}  // namespace livgm::core
