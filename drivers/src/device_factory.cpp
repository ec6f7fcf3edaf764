// SPDX-License-Identifier: MIT
#include "livgm/drivers/device_factory.hpp"

#include "../livox/livox_lidar.hpp"
#include "../sim/sim_avia.hpp"
#include "../sim/sim_camera.hpp"
#include "../sim/sim_imu.hpp"
#include "../sim/sim_lidar.hpp"

namespace livgm::drivers {
namespace {

SimulatedAviaSpec simulatedAviaSpec(const core::LidarDescription& d) {
    SimulatedAviaSpec spec;
    spec.name = d.name + "-sim";
    spec.ip = d.livox.simulator.ip;
    if (!d.livox.broadcastCode.empty()) spec.broadcastCode = d.livox.broadcastCode;
    spec.discoveryPort = d.livox.discoveryPort;
    spec.initSeconds = d.livox.simulator.initSeconds;
    spec.timeSync = d.livox.simulator.timeSync;
    spec.extrinsic = d.extrinsic;
    spec.rangeNoiseM = d.rangeNoiseM;
    return spec;
}

}  // namespace

core::Result<std::vector<std::unique_ptr<Device>>> createDevices(const core::RigDescription& rig) {
    std::vector<std::unique_ptr<Device>> devices;
    // Every simulated device of a rig draws from one world with one time origin, so LiDAR,
    // IMU and camera agree on where the rig is at any instant.
    std::shared_ptr<const sim::World> world;
    if (rig.hasWorld) {
        auto made = sim::World::fromDescription(rig.world, core::rigNow());
        if (!made.isOk()) return core::Status(core::StatusCode::InvalidInput, rig.sourceFile + ": world: " + made.status().message());
        world = std::move(made).value();
    }
    const auto needWorld = [&](const std::string& name) -> core::Status {
        if (world) return core::Status::ok();
        return core::Status(
            core::StatusCode::InvalidInput,
            rig.sourceFile + ": device '" + name + "' is simulated but the rig has no world");
    };
    for (const auto& d : rig.lidars) {
        if (d.driver == "livox") {
            if (d.livox.simulator.enabled) {
                // The simulated device comes first, so it is up when its driver starts listening.
                if (auto s = needWorld(d.name); !s.isOk()) return s;
                auto avia = createSimulatedAvia(simulatedAviaSpec(d), world);
                if (!avia.isOk()) {
                    return core::Status(core::StatusCode::InvalidInput,
                                        rig.sourceFile + ": " + d.name + ".simulator: " + avia.status().message());
                }
                devices.push_back(std::move(avia).value());
            }
            devices.push_back(std::make_unique<livox::LivoxLidar>(d));
            continue;
        }
        if (auto s = needWorld(d.name); !s.isOk()) return s;
        devices.push_back(std::make_unique<sim::SimLidar>(d, world));
    }
    for (const auto& d : rig.imus) {
        if (auto s = needWorld(d.name); !s.isOk()) return s;
        devices.push_back(std::make_unique<sim::SimImu>(d, world));
    }
    for (const auto& d : rig.cameras) {
        if (auto s = needWorld(d.name); !s.isOk()) return s;
        devices.push_back(std::make_unique<sim::SimCamera>(d, world));
    }
    return devices;
}

}  // namespace livgm::drivers
