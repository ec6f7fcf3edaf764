// SPDX-License-Identifier: MIT
#include "livgm/core/memory_policy.hpp"

#include <malloc.h>

namespace livgm::core {

void keepLargeBuffersInHeap() {
    // Up to 64 MB per allocation comes from the heap, and up to 512 MB of freed heap is kept
    // for reuse instead of being handed back at once: the queue's memory budget is what bounds
    // the total, not the allocator.
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace livgm::core
