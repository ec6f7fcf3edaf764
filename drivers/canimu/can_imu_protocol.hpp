// SPDX-License-Identifier: MIT
// CanImuProtocol: how an IMU's samples are laid out in CAN frames. A preset turns frames into
// samples of the sensor's own channels; the driver maps the channels onto axes and publishes.
// A new IMU is a new preset: the socket code does not change.
#pragma once

#include <linux/can.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "livgm/core/rig_description.hpp"

namespace livgm::drivers::canimu {

// Status bits of a channel (the Bosch MM7.10's STAT nibbles).
inline constexpr uint8_t kImuUnavailable = 0x1;
inline constexpr uint8_t kImuSignalFailure = 0x2;
inline constexpr uint8_t kImuInitialising = 0x4;

// One sample in the sensor's channels, before the rig file's axis mapping.
struct CanImuChannels {
    double rollDegS = 0, pitchDegS = 0, yawDegS = 0;  // rates about the sensor's x, y, z
    double axG = 0, ayG = 0, azG = 0;
    bool hasPitch = true;      // false on a five-axis sensor
    uint8_t status = 0;        // the OR of every channel's status bits
    double temperatureC = NAN;  // NaN where the sensor sends none (or flags it invalid)
    uint8_t counter = 0;       // the sample's message counter
    int64_t firstFrameNs = 0;  // receive times of its first and last frame
    int64_t lastFrameNs = 0;
};

enum class FrameOutcome {
    Partial,      // a frame of a sample still being assembled
    Sample,       // the last frame of a complete sample: `sample` holds it
    WrongLength,  // a frame of the preset's IDs with the wrong DLC; its sample is dropped
    UnknownId,    // not one of the preset's IDs
    Incomplete,   // a frame out of order or with another counter: the sample before it is dropped
    Discarded,    // a later frame of a sample already dropped (counted once, by the frame that dropped it)
    AllZero,      // a complete sample of raw zeros (the sensor sends them while it starts)
};

class CanImuProtocol {
  public:
    virtual ~CanImuProtocol() = default;
    // The data frames' standard IDs, for the receive filters.
    virtual const std::vector<uint32_t>& ids() const = 0;
    virtual FrameOutcome accept(const can_frame& frame, int64_t receiveNs, CanImuChannels& sample) = 0;
};

// The preset of the rig file's `can.protocol`, with its IDs and scaling.
std::unique_ptr<CanImuProtocol> makeCanImuProtocol(const core::CanImuSettings& settings);

}  // namespace livgm::drivers::canimu
