// SPDX-License-Identifier: MIT
// The simulated Avia as apps see it: a Device that speaks Livox SDK 1 on loopback, with the
// faults a field engineer meets as switches.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "livgm/core/rig_description.hpp"
#include "livgm/drivers/device.hpp"

namespace livgm::drivers {

struct SimulatedAviaSpec {
    std::string name = "avia-sim";
    std::string ip = "127.0.0.2";  // binds <ip>:65000
    std::string broadcastCode = "SIMAVIA00000001";
    std::string hostIp = "127.0.0.1";  // where broadcasts go
    uint16_t discoveryPort = 55000;
    std::string returnMode = "single";  // until the host sets one: single | dual | triple
    double initSeconds = 2;
    std::string timeSync = "none";  // none | ptp | gps | pps
    bool allowNonLoopback = false;
    std::chrono::milliseconds hostTimeout{5000};
    core::Extrinsic extrinsic;
    double rangeNoiseM = 0.02;
    // time_sync pps: count from the sync service's PPS edges (/sync/trigger) instead of
    // assuming one on every whole second.
    bool ppsFromSync = false;
    core::SimulatedClock clock;  // of its timestamps with time_sync none
    bool imuNoise = false;       // its IMU with the BMI088's noise (aviaBuiltInImu), or exact
    core::ImuTurnOnBias imuBias;  // its IMU's offsets, added with either setting
};

class SimulatedAvia : public Device {
public:
    virtual void setErrorState(bool error) = 0;
    virtual void setTimeSyncLost(bool lost) = 0;
    // Measures but does not send the next `count` point packets, as a lossy link would.
    virtual void dropPointPackets(uint32_t count) = 0;
    virtual bool hostConnected() const = 0;
    virtual bool sampling() const = 0;
};

// The SDK 1 commands the simulator answers, one line each: set/id, name, request and reply
// sizes, or that the Avia refuses it. For `livgm sim avia --help`.
std::string simulatedAviaCommandTable();

// The spec is checked here: a bad address or code is an InvalidInput error that says so.
core::Result<std::unique_ptr<SimulatedAvia>> createSimulatedAvia(const SimulatedAviaSpec& spec,
                                                                 const core::WorldDescription& world,
                                                                 core::Stamp worldOrigin);

// The Avia's built-in BMI088 as the simulators measure it, in `sim world` and in this device's
// IMU packets alike: 200 Hz, white noise from the BMI088 data sheet (gyro 0.014 °/s/√Hz,
// accelerometer 175 µg/√Hz), mounted where the LiDAR is, with the rig file's turn-on offsets.
core::ImuDescription aviaBuiltInImu(const core::Extrinsic& lidarExtrinsic, const core::ImuTurnOnBias& bias);

}  // namespace livgm::drivers
