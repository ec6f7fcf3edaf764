// SPDX-License-Identifier: MIT
// The camera's own clock, read on demand. A GenICam camera latches its timestamp counter on a
// command and then holds that count in a register: GigE Vision's GevTimestampControlLatch and
// GevTimestampValue (the Hikrobot MV-CA013 family), or SFNC's TimestampLatch and
// TimestampLatchValue (USB3 Vision and newer GigE cameras), in ticks of
// GevTimestampTickFrequency (1 GHz where the camera does not say). Each sample is a pair for
// the camera's clock model: the latched device time, and the rig time by which the host had
// it (the end of the read that returned it), so that, as the model requires, the rig time is
// never early; it is late by at most the round trip of the command and the read, and a sample
// is the fastest of a few latches. Unlike a frame's arrival, it is not late by the exposure,
// readout and transfer.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "livgm/core/status.hpp"
#include "livgm/core/stamp.hpp"

// Aravis's camera, as arv.h declares it (so that the tick arithmetic is testable without it).
typedef struct _ArvCamera ArvCamera;

namespace livgm::drivers::camera {

// ticks of a clock at `ticksPerSecond`, in nanoseconds, exact for any 64-bit count.
int64_t ticksToNanoseconds(int64_t ticks, int64_t ticksPerSecond);

class TimestampLatch {
  public:
    struct Sample {
        int64_t deviceNs = 0;
        core::Stamp rigTime;      // when the read that returned the count was answered
        int64_t roundTripNs = 0;  // from the command's start to rigTime
    };

    // The latch this camera has, or nullopt with the reason in `why`.
    static std::optional<TimestampLatch> find(ArvCamera* camera, std::string& why);

    // The fastest of a few latches (each a command, then a read of the count).
    core::Result<Sample> sample(ArvCamera* camera);

    // "GevTimestampControlLatch/GevTimestampValue at 1000000000 Hz", for the log.
    std::string describe() const;

  private:
    // A count equal to the last one read is a latch the camera has not served yet: it is read
    // again (up to ten times, 0.2 ms apart).
    core::Result<Sample> latchOnce(ArvCamera* camera);
    TimestampLatch(std::string command, std::string value, int64_t ticksPerSecond)
        : command_(std::move(command)), value_(std::move(value)), ticksPerSecond_(ticksPerSecond) {}

    std::string command_, value_;
    int64_t ticksPerSecond_;
    std::optional<int64_t> lastTicks_;
};

}  // namespace livgm::drivers::camera
