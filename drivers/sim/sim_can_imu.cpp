// SPDX-License-Identifier: MIT
#include "sim_can_imu.hpp"

#include <cmath>

namespace livgm::drivers::sim {

namespace {
constexpr double kGravity = 9.80665;
}  // namespace

canimu::CanImuChannels channelsFor(const core::CanImuSettings& settings, const Eigen::Vector3d& gyro,
                                   const Eigen::Vector3d& accel) {
    canimu::CanImuChannels c;
    c.hasPitch = settings.protocol != "mm5.10";
    c.temperatureC = 35;
    for (int i = 0; i < 3; ++i) {
        for (const auto* axes : {&settings.gyroAxes, &settings.accelAxes}) {
            const std::string& axis = (*axes)[i];
            const bool negated = !axis.empty() && axis[0] == '-';
            const std::string name = negated ? axis.substr(1) : axis;
            const double sign = negated ? -1 : 1;
            const double rate = sign * gyro[i] * 180 / M_PI, g = sign * accel[i] / kGravity;
            if (name == "roll") c.rollDegS = rate;
            if (name == "pitch") c.pitchDegS = rate;
            if (name == "yaw") c.yawDegS = rate;
            if (name == "ax") c.axG = g;
            if (name == "ay") c.ayG = g;
            if (name == "az") c.azG = g;
        }
    }
    return c;
}

SimCanImu::SimCanImu(const core::ImuDescription& description, std::shared_ptr<const World> world,
                     std::shared_ptr<canimu::FakeCanBus> bus)
    : PeriodicDevice(description.name + "-sim", periodOf(description.rateHz), world->clockOrigin()),
      description_(description),
      model_(description, world),
      bus_(std::move(bus)) {
    const auto& can = description.can;
    std::copy_n(can.ids.begin(), 3, layout_.ids.begin());
    layout_.rateLsbDegS = can.rateLsbDegS, layout_.rateOffsetDegS = can.rateOffsetDegS;
    layout_.accelLsbG = can.accelLsbG, layout_.accelOffsetG = can.accelOffsetG;
    layout_.fiveAxis = can.protocol == "mm5.10";
}

void SimCanImu::produce(core::Stamp stamp) {
    const ImuMeasurementModel::Reading r = model_.measure(stamp);
    const auto frames = canimu::encodeBoschMm(layout_, channelsFor(description_.can, r.gyro, r.accel), counter_);
    counter_ = static_cast<uint8_t>((counter_ + 1) & 0x0F);
    bool sent = true;
    for (const auto& f : frames) sent = bus_->send(f).isOk() && sent;
    ++(sent ? samples_ : dropped_);
}

std::map<std::string, uint64_t> SimCanImu::counters() const {
    return {{"samples_sent", samples_.load()}, {"samples_not_sent", dropped_.load()}};
}

}  // namespace livgm::drivers::sim
