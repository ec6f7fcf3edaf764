// SPDX-License-Identifier: MIT
#include "livgm/core/stamp.hpp"

#include <time.h>

namespace livgm::core {

Stamp rigNow() {
    timespec ts{};
    clock_gettime(CLOCK_REALTIME, &ts);
    return Stamp::fromNanoseconds(static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec);
}

}  // namespace livgm::core
