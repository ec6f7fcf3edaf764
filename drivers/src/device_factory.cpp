// SPDX-License-Identifier: MIT
#include "livgm/drivers/device_factory.hpp"

#include <cmath>

#include "../camera/aravis_camera.hpp"
#include "../canimu/can_imu.hpp"
#include "../canimu/fake_can_bus.hpp"
#include "../canimu/socketcan_transport.hpp"
#include "../l515/fake_video_node.hpp"
#include "../l515/l515_discovery.hpp"
#include "../l515/l515_stream.hpp"
#include "../l515/linux_video_device.hpp"
#include "../livox/livox_lidar.hpp"
#include "../sim/sim_avia.hpp"
#include "../sim/sim_camera.hpp"
#include "../sim/sim_can_imu.hpp"
#include "../sim/sim_gige_camera.hpp"
#include "../sim/sim_imu.hpp"
#include "../sim/sim_l515.hpp"
#include "../sim/sim_lidar.hpp"

namespace livgm::drivers {
namespace {

SimulatedAviaSpec simulatedAviaSpec(const core::LidarDescription& d, const core::SyncDescription& sync) {
    SimulatedAviaSpec spec;
    spec.name = d.name + "-sim";
    spec.ip = d.livox.simulator.ip;
    if (!d.livox.broadcastCode.empty()) spec.broadcastCode = d.livox.broadcastCode;
    spec.discoveryPort = d.livox.discoveryPort;
    spec.initSeconds = d.livox.simulator.initSeconds;
    spec.timeSync = d.livox.simulator.timeSync;
    spec.clock = d.livox.simulator.clock;
    spec.imuNoise = d.livox.simulator.imuNoise == "bmi088";
    spec.imuBias = d.livox.simulator.imuBias;
    spec.extrinsic = d.extrinsic;
    spec.rangeNoiseM = d.rangeNoiseM;
    // On a rig whose sync service drives a PPS line, that line is what the Avia's input sees.
    spec.ppsFromSync = sync.pps.enabled && spec.timeSync == "pps";
    return spec;
}

// The Avia's built-in IMU as the simulated Avia pushes it: on <prefix>/imu.
core::ImuDescription builtInImuOf(const core::LidarDescription& d) {
    core::ImuDescription imu = aviaBuiltInImu(d.extrinsic, d.livox.simulator.imuBias);
    imu.name = d.name + "-imu";
    imu.driver = "sim";
    imu.topic = d.topicPrefix + "/imu";
    imu.frameId = d.livox.imuFrameId;
    return imu;
}

}  // namespace

core::Result<std::vector<std::unique_ptr<Device>>> createDevices(
    const core::RigDescription& rig, DeviceMode mode, std::optional<core::Stamp> worldOrigin,
    std::shared_ptr<const sim::World>* worldOut, core::ClockProvider* clocks) {
    std::vector<std::unique_ptr<Device>> devices;
    // Every simulated device of a rig draws from one world with one time origin, so LiDAR,
    // IMU and camera agree on where the rig is at any instant.
    std::shared_ptr<const sim::World> world;
    if (rig.hasWorld) {
        auto made = sim::World::fromDescription(rig.world, worldOrigin);
        if (!made.isOk()) return core::Status(core::StatusCode::InvalidInput, rig.sourceFile + ": world: " + made.status().message());
        world = std::move(made).value();
    }
    if (worldOut) *worldOut = world;
    const auto needWorld = [&](const std::string& name) -> core::Status {
        if (world) return core::Status::ok();
        return core::Status(
            core::StatusCode::InvalidInput,
            rig.sourceFile + ": device '" + name + "' is simulated but the rig has no world");
    };
    const auto needClocks = [&](const std::string& name) -> core::Status {
        if (clocks) return core::Status::ok();
        return core::Status(core::StatusCode::Internal, "device '" + name + "' needs the sync service's clock models");
    };
    for (const auto& d : rig.lidars) {
        if (d.driver == "livox" && mode == DeviceMode::Offline) {
            if (!d.livox.simulator.enabled) {
                return core::Status(core::StatusCode::InvalidInput,
                                    rig.sourceFile + ": lidar '" + d.name +
                                        "' is a real device; offline generation needs every device simulated");
            }
            if (auto s = needWorld(d.name); !s.isOk()) return s;
            devices.push_back(std::make_unique<sim::SimLidar>(d, world));
            if (d.livox.imu) devices.push_back(std::make_unique<sim::SimImu>(builtInImuOf(d), world));
            continue;
        }
        if (d.driver == "livox") {
            if (d.livox.simulator.enabled) {
                // The simulated device comes first, so it is up when its driver starts listening.
                if (auto s = needWorld(d.name); !s.isOk()) return s;
                auto avia = createSimulatedAvia(simulatedAviaSpec(d, rig.sync), world);
                if (!avia.isOk()) {
                    return core::Status(core::StatusCode::InvalidInput,
                                        rig.sourceFile + ": " + d.name + ".simulator: " + avia.status().message());
                }
                devices.push_back(std::move(avia).value());
            }
            if (auto s = needClocks(d.name); !s.isOk()) return s;
            devices.push_back(std::make_unique<livox::LivoxLidar>(d, clocks->clockFor("lidar/" + d.name)));
            continue;
        }
        if (auto s = needWorld(d.name); !s.isOk()) return s;
        devices.push_back(std::make_unique<sim::SimLidar>(d, world));
    }
    for (const auto& d : rig.imus) {
        if (d.driver == "canimu" && mode == DeviceMode::Offline && !d.can.simulated) {
            return core::Status(core::StatusCode::InvalidInput,
                                rig.sourceFile + ": imu '" + d.name +
                                    "' is a real device; offline generation needs every device simulated");
        }
        if (d.driver == "canimu" && mode != DeviceMode::Offline) {
            if (auto s = needClocks(d.name); !s.isOk()) return s;
            canimu::CanTransportOpener open;
            if (d.can.simulated) {
                // The simulated IMU sends its frames on a fake bus that only its driver reads.
                if (auto s = needWorld(d.name); !s.isOk()) return s;
                auto bus = canimu::FakeCanBus::create("simulated " + d.can.interface);
                if (!bus.isOk()) return bus.status();
                devices.push_back(std::make_unique<sim::SimCanImu>(d, world, bus.value()));
                open = [bus = bus.value()]() -> core::Result<std::unique_ptr<canimu::CanTransport>> {
                    return bus->transport();
                };
            } else {
                open = [interface = d.can.interface] { return canimu::SocketCanTransport::open(interface); };
            }
            devices.push_back(std::make_unique<canimu::CanImu>(d, std::move(open), clocks->clockFor("can/" + d.name)));
            continue;
        }
        // Offline, a simulated CAN IMU measures the same samples without the bus in between.
        if (auto s = needWorld(d.name); !s.isOk()) return s;
        devices.push_back(std::make_unique<sim::SimImu>(d, world));
    }
    for (const auto& d : rig.cameras) {
        if (d.driver == "aravis" && d.aravis.simulator.enabled && mode == DeviceMode::Offline) {
            // Offline generation renders the same frames without the protocol in between.
            if (auto s = needWorld(d.name); !s.isOk()) return s;
            devices.push_back(std::make_unique<sim::SimCamera>(d, world));
            continue;
        }
        if (d.driver == "aravis") {
            if (mode == DeviceMode::Offline) {
                return core::Status(core::StatusCode::InvalidInput,
                                    rig.sourceFile + ": camera '" + d.name +
                                        "' is a real device; offline generation needs every device simulated");
            }
            if (d.aravis.simulator.enabled) {
                // The simulated camera comes first, so it answers when its driver opens it.
                if (auto s = needWorld(d.name); !s.isOk()) return s;
                auto camera = std::make_unique<sim::SimGigeCamera>(d, world);
                // On line0 its trigger input is the rig's trigger line, where this process has it.
                if (clocks && d.aravis.trigger == "line0") camera->connectTriggerInput(*clocks);
                devices.push_back(std::move(camera));
            }
            if (auto s = needClocks(d.name); !s.isOk()) return s;
            devices.push_back(std::make_unique<camera::AravisCamera>(d, clocks->clockFor("camera/" + d.name),
                                                                     clocks->exposureMatcher()));
            continue;
        }
        if (d.driver == "l515" && mode != DeviceMode::Offline) {
            if (auto s = needClocks(d.name); !s.isOk()) return s;
            const l515::StreamKind kind = *l515::streamKindOf(d.encoding);  // the rig file checked it
            l515::StreamNodeOpener open;
            if (d.l515.simulated) {
                // The simulated stream serves its frames on a fake node that only its driver opens.
                if (auto s = needWorld(d.name); !s.isOk()) return s;
                const std::string path = "/dev/sim-" + d.name;
                auto node = l515::FakeVideoNode::create(kind == l515::StreamKind::Color ? l515::l515ColorNodeSpec(path)
                                                                                       : l515::l515DepthNodeSpec(path));
                devices.push_back(std::make_unique<sim::SimL515>(d, world, node));
                open = [node, kind]() -> core::Result<std::unique_ptr<l515::VideoDevice>> {
                    auto handle = node->open();
                    if (!handle.isOk()) return handle.status();
                    return l515::checkL515Node(kind, std::move(handle).value());
                };
            } else {
                open = [settings = d.l515, kind] {
                    return l515::openL515Node(kind, settings.device, settings.serial, "/sys", "/dev",
                                              l515::LinuxVideoDevice::open);
                };
            }
            devices.push_back(std::make_unique<l515::L515Stream>(d, std::move(open), clocks->clockFor("v4l2/" + d.name)));
            continue;
        }
        if (d.driver == "l515" && !d.l515.simulated) {
            return core::Status(core::StatusCode::InvalidInput,
                                rig.sourceFile + ": camera '" + d.name +
                                    "' is a real device; offline generation needs every device simulated");
        }
        // Offline (and for driver sim), the frames are rendered without the V4L2 layer between.
        if (auto s = needWorld(d.name); !s.isOk()) return s;
        devices.push_back(std::make_unique<sim::SimCamera>(d, world));
    }
    return devices;
}

}  // namespace livgm::drivers
