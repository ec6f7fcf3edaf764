// SPDX-License-Identifier: MIT
// AxisMapping: the rig file's gyro_axes and accel_axes ("-roll", "ay", "none"), parsed once,
// between a sensor's channels (°/s and g) and the IMU frame's axes (rad/s and m/s²). The driver
// maps one way, the simulated twin the other.
#pragma once

#include <array>

#include "can_imu_protocol.hpp"

namespace livgm::drivers::canimu {

enum class ImuChannel { Roll, Pitch, Yaw, Ax, Ay, Az, None };

struct AxisSource {
    ImuChannel channel = ImuChannel::None;
    double sign = 1;
};

struct AxisMapping {
    std::array<AxisSource, 3> gyro, accel;  // x, y, z of the IMU frame
};

// The settings were checked when the rig file was read: every name is a channel or "none".
AxisMapping axisMappingOf(const core::CanImuSettings& settings);

struct ImuFrameReading {
    std::array<double, 3> gyroRadS{}, accelMS2{};
};
ImuFrameReading toImuFrame(const AxisMapping& mapping, const CanImuChannels& channels);
// The channels the driver reads as `reading` (a channel no axis takes stays zero).
CanImuChannels fromImuFrame(const AxisMapping& mapping, const ImuFrameReading& reading);

}  // namespace livgm::drivers::canimu
