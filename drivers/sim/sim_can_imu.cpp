// SPDX-License-Identifier: MIT
#include "sim_can_imu.hpp"

#include <cmath>

namespace livgm::drivers::sim {

SimCanImu::SimCanImu(const core::ImuDescription& description, std::shared_ptr<const World> world,
                     std::shared_ptr<canimu::FakeCanBus> bus)
    : PeriodicDevice(description.name + "-sim", periodOf(description.rateHz), world->clockOrigin()),
      model_(description, world),
      layout_(canimu::boschMmLayoutOf(description.can)),
      axes_(canimu::axisMappingOf(description.can)),
      bus_(std::move(bus)) {}

void SimCanImu::produce(core::Stamp stamp) {
    const ImuMeasurementModel::Reading r = model_.measure(stamp);
    canimu::CanImuChannels channels =
        canimu::fromImuFrame(axes_, {{r.gyro.x(), r.gyro.y(), r.gyro.z()}, {r.accel.x(), r.accel.y(), r.accel.z()}});
    channels.hasPitch = !layout_.fiveAxis;
    channels.temperatureC = 35;
    const auto frames = canimu::encodeBoschMm(layout_, channels, counter_);
    counter_ = static_cast<uint8_t>((counter_ + 1) & 0x0F);
    bool sent = true;
    for (const auto& f : frames) sent = bus_->send(f).isOk() && sent;
    ++(sent ? samples_ : dropped_);
}

std::map<std::string, uint64_t> SimCanImu::counters() const {
    return {{"samples_sent", samples_.load()}, {"samples_not_sent", dropped_.load()}};
}

}  // namespace livgm::drivers::sim
