// SPDX-License-Identifier: MIT
// SimCanImu: the simulated twin of a CAN IMU. Measures the world's motion like SimImu, and
// sends each sample as the sensor does, as the frames of the rig file's protocol preset on a
// fake CAN bus, so the rig's canimu driver reads it through its own code.
#pragma once

#include <atomic>

#include "../canimu/axis_mapping.hpp"
#include "../canimu/bosch_mm_protocol.hpp"
#include "../canimu/fake_can_bus.hpp"
#include "livgm/drivers/periodic_device.hpp"
#include "sim_imu.hpp"

namespace livgm::drivers::sim {

class SimCanImu final : public PeriodicDevice {
  public:
    SimCanImu(const core::ImuDescription& description, std::shared_ptr<const World> world,
              std::shared_ptr<canimu::FakeCanBus> bus);
    std::map<std::string, uint64_t> counters() const override;

  private:
    void produce(core::Stamp stamp) override;

    ImuMeasurementModel model_;
    const canimu::BoschMmLayout layout_;
    const canimu::AxisMapping axes_;
    std::shared_ptr<canimu::FakeCanBus> bus_;
    uint8_t counter_ = 0;
    std::atomic<uint64_t> samples_{0}, dropped_{0};
};

}  // namespace livgm::drivers::sim
