// SPDX-License-Identifier: MIT
// ExposureMatcher: gives a hardware-triggered camera frame the rig time of the trigger edge that
// exposed it. The camera driver asks with what it knows of the frame (the camera's frame id and
// its own estimate of the exposure in rig time, from the camera's clock model or the host's
// receive time); the sync module implements it from the edges it generated or captured.
#pragma once

#include <cstdint>

#include "livgm/core/stamp.hpp"

namespace livgm::core {

struct ExposureStamp {
    Stamp stamp;             // the edge's rig time; the fallback when unmatched
    bool matched = false;
    uint32_t edgeSequence = 0;  // of the edge, 0 when unmatched
};

class ExposureMatcher {
  public:
    virtual ~ExposureMatcher() = default;
    // Called on the camera driver's thread, once per frame in arrival order.
    virtual ExposureStamp match(uint32_t frameId, Stamp estimate) = 0;
    // The camera was lost and found again: its frame ids and clock start over.
    virtual void cameraRestarted() = 0;
};

}  // namespace livgm::core
