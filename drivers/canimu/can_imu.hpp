// SPDX-License-Identifier: MIT
// CanImu: an IMU on a CAN bus. Reads frames through a CanTransport, assembles them into samples
// with the rig file's protocol preset, maps the channels onto the IMU frame's axes, and
// publishes sensor_msgs/Imu in SI units. Stamps: the kernel receive time of each sample's first
// frame against the sensor's own sample count, through the min-delay clock model "can/<name>". Health, the bus's error state and every
// drop are on the status topic (<topic's parent>/status, e.g. /imu/status).
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <thread>

#include "axis_mapping.hpp"
#include "can_bus_state.hpp"
#include "can_imu_protocol.hpp"
#include "can_transport.hpp"
#include "livgm/core/clock_model.hpp"
#include "livgm/drivers/status_thread_device.hpp"

namespace livgm::drivers::canimu {

// Opens the bus: the real SocketCAN interface on the rig, a fake bus for the simulated twin.
using CanTransportOpener = std::function<core::Result<std::unique_ptr<CanTransport>>()>;

class CanImu final : public StatusThreadDevice<core::ImuStatus> {
  public:
    CanImu(const core::ImuDescription& description, CanTransportOpener open,
           std::shared_ptr<core::ClockModel> clock);
    ~CanImu() override;

    const std::string& name() const override { return description_.name; }
    // Opens the bus once: a missing interface or a kernel without CAN fails here, with a
    // message that says what to check. Later losses reopen on their own.
    core::Status configure(core::Bus& bus) override;
    std::map<std::string, uint64_t> counters() const override;
    std::string lastError() const override;

  private:
    core::Status openBus();
    void run() override;
    void beforeRun() override { lastFrame_ = std::chrono::steady_clock::now(); }
    void drain();
    void onDataFrame(const ReceivedCanFrame& received);
    void publishSample(const CanImuChannels& sample);
    // The sample's device time: its place in the sensor's sample count (and a clock pair).
    int64_t sampleTime(const CanImuChannels& sample);
    void lose(const std::string& why);

    const core::ImuDescription description_;
    CanTransportOpener open_;
    std::shared_ptr<core::ClockModel> clock_;
    std::unique_ptr<CanImuProtocol> protocol_;
    const AxisMapping axes_;
    std::unique_ptr<CanTransport> transport_;

    CanBusState busState_;
    std::optional<int64_t> sampleIndex_;  // since the link came up
    uint8_t lastCounter_ = 0;
    int64_t lastSampleNs_ = 0;
    std::chrono::steady_clock::time_point lastFrame_{}, nextOpen_{};
};

// The status topic of an IMU publishing on `topic`: its sibling "status" (/imu/data -> /imu/status).
std::string statusTopicFor(const std::string& topic);

}  // namespace livgm::drivers::canimu
