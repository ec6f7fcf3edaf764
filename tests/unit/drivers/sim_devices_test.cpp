// The simulated twins behind the Device contract: rates, per-point timing, and measurements
// that agree with the analytic world they are drawn from.
#include <gtest/gtest.h>

#include <thread>

#include "../../../drivers/sim/sim_camera.hpp"
#include "../../../drivers/sim/sim_imu.hpp"
#include "../../../drivers/sim/sim_lidar.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/drivers/device_factory.hpp"
#include "livgm/sync/clock_board.hpp"

namespace livgm::drivers::sim {
namespace {

std::shared_ptr<const sim::World> makeWorld(const core::WorldDescription& d, core::Stamp origin) {
    auto world = sim::World::fromDescription(d, origin);
    EXPECT_TRUE(world.isOk()) << world.status().message();
    return world.value();
}

std::vector<core::Message> drain(core::MessageQueue& queue) {
    std::vector<core::Message> messages;
    while (auto m = queue.pop(std::chrono::milliseconds(0))) messages.push_back(*m);
    return messages;
}

// Produces `count` samples on the device's time grid starting at `first`, without waiting
// for real time, so the tests hold on any machine and under sanitizers.
std::vector<core::Message> sample(PeriodicDevice& device, core::Stamp first, core::Duration period,
                                  int count) {
    core::Bus bus;
    auto queue = bus.subscribe("test", 100000);
    EXPECT_TRUE(device.configure(bus).isOk());
    for (int i = 0; i < count; ++i) EXPECT_TRUE(device.produceAt(first + period * i).isOk());
    return drain(*queue);
}

core::WorldDescription walk() { return {}; }

}  // namespace

TEST(SimLidar, PublishesAvia240kPointsPerSecondInTimedScans) {
    auto world = makeWorld(walk(), core::rigNow());
    core::LidarDescription description;
    description.name = "avia";
    SimLidar lidar(description, world);
    const auto messages = sample(lidar, world->origin(), std::chrono::milliseconds(100), 3);
    ASSERT_EQ(messages.size(), 3u);
    for (const auto& m : messages) {
        EXPECT_EQ(m.topic, "/livox/lidar");
        const auto& cloud = *std::get<std::shared_ptr<const core::PointCloud>>(m.payload);
        // The room is closed: every one of the 24 000 rays of a 100 ms scan returns.
        EXPECT_EQ(cloud.points.size(), 24000u);
        EXPECT_EQ(cloud.points.front().offsetNs, 0u);
        EXPECT_NEAR(cloud.points[1].offsetNs, 4167, 1);
        EXPECT_LT(cloud.points.back().offsetNs, 100'000'000u);
        for (size_t i = 1; i < cloud.points.size(); ++i)
            ASSERT_GE(cloud.points[i].offsetNs, cloud.points[i - 1].offsetNs);
    }
    EXPECT_EQ(lidar.counters().at("scans"), 3u);
    EXPECT_EQ(lidar.counters().at("points"), 72000u);
}

TEST(SimLidar, PointsLieOnTheWorldsSurfacesWithinTheNoise) {
    const core::Stamp origin = core::rigNow();
    auto world = makeWorld(walk(), origin);
    core::LidarDescription description;
    description.name = "avia";
    description.rangeNoiseM = 0.02;
    SimLidar lidar(description, world);
    const auto messages =
        sample(lidar, origin + std::chrono::seconds(2), std::chrono::milliseconds(100), 1);
    ASSERT_EQ(messages.size(), 1u);
    const auto& cloud = *std::get<std::shared_ptr<const core::PointCloud>>(messages[0].payload);
    // Re-measure each point's ray in the world at the point's own time: the reported range
    // differs from the true one by the configured noise, so 3σ bounds nearly all of them.
    int outliers = 0;
    double sumSquares = 0;
    for (const auto& p : cloud.points) {
        const Eigen::Vector3d v(p.x, p.y, p.z);
        const RigPose pose = world->poseAt(cloud.header.stamp + core::Duration(p.offsetNs));
        const auto hit = world->raycast(pose.position, pose.orientation * v.normalized(), 200);
        ASSERT_TRUE(hit.has_value());
        const double error = v.norm() - hit->range;
        sumSquares += error * error;
        if (std::abs(error) > 0.06) ++outliers;
    }
    EXPECT_NEAR(std::sqrt(sumSquares / cloud.points.size()), 0.02, 0.003);
    EXPECT_LT(outliers, static_cast<int>(cloud.points.size() / 100));
}

TEST(SimImu, AtRestMeasuresGravityAndNoRotation) {
    core::WorldDescription still;
    still.trajectory = "still";
    auto world = makeWorld(still, core::rigNow());
    core::ImuDescription description;
    description.name = "imu";
    SimImu imu(description, world);
    const auto messages = sample(imu, world->origin(), std::chrono::milliseconds(5), 50);
    ASSERT_EQ(messages.size(), 50u);
    for (const auto& m : messages) {
        const auto& sample = *std::get<std::shared_ptr<const core::Imu>>(m.payload);
        EXPECT_NEAR(sample.linearAcceleration.z, 9.80665, 1e-6);
        EXPECT_NEAR(sample.linearAcceleration.x, 0, 1e-6);
        EXPECT_NEAR(sample.angularVelocity.z, 0, 1e-6);
    }
}

TEST(PeriodicDevice, RunsOnItsOwnThreadOnTheSharedTimeGrid) {
    core::WorldDescription still;
    still.trajectory = "still";
    const core::Stamp origin = core::rigNow();
    auto world = makeWorld(still, origin);
    core::ImuDescription description;
    description.name = "imu";
    SimImu imu(description, world);
    core::Bus bus;
    auto queue = bus.subscribe("test", 10000);
    EXPECT_EQ(imu.state(), DeviceState::Unconfigured);
    EXPECT_FALSE(imu.start().isOk());  // start before configure is refused
    ASSERT_TRUE(imu.configure(bus).isOk());
    EXPECT_EQ(imu.state(), DeviceState::Configured);
    ASSERT_TRUE(imu.start().isOk());
    EXPECT_EQ(imu.state(), DeviceState::Running);
    EXPECT_FALSE(imu.produceAt(origin).isOk());  // not while the thread owns the device
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ASSERT_TRUE(imu.stop().isOk());
    EXPECT_EQ(imu.state(), DeviceState::Configured);
    const auto messages = drain(*queue);
    ASSERT_GE(messages.size(), 2u);
    for (const auto& m : messages) {
        // Every stamp sits on origin + k * 5 ms, whatever the scheduling.
        EXPECT_EQ((m.header().stamp - origin).count() % 5'000'000, 0);
        EXPECT_GE(m.header().receiveTime, m.header().stamp);
    }
    EXPECT_EQ(imu.counters().at("samples"), messages.size());
}

TEST(SimImu, WalkingTurnsAtTheTrajectorysYawRate) {
    auto world = makeWorld(walk(), core::rigNow());
    // 1 m/s on a 1.5 m circle: a mean yaw rate of 1/1.5 rad/s once the walk is at full pace
    // (after the 1 s still and the 2 s walk-off); sway averages out over 1 s.
    double sum = 0;
    const int n = 1000;
    for (int i = 0; i < n; ++i) {
        sum += world->motionAt(world->origin() + std::chrono::milliseconds(3000 + i * 10))
                   .angularVelocity.z();
    }
    EXPECT_NEAR(sum / n, 1 / 1.5, 0.02);
}

TEST(SimCamera, DeliversTexturedBayerFramesWithCameraInfo) {
    auto world = makeWorld(walk(), core::rigNow());
    core::CameraDescription description;
    description.name = "camera";
    description.width = 160, description.height = 128;
    description.intrinsics = {100, 100, 80, 64};
    description.distortion = {0, 0, 0, 0, 0};
    SimCamera camera(description, world);
    const auto messages = sample(camera, world->origin(), std::chrono::milliseconds(100), 2);
    ASSERT_EQ(messages.size(), 4u);
    const auto& image = *std::get<std::shared_ptr<const core::Image>>(messages[0].payload);
    EXPECT_EQ(messages[0].topic, "/camera/image_raw");
    EXPECT_EQ(image.encoding, "bayer_rggb8");
    EXPECT_EQ(image.data.size(), 160u * 128u);
    // Texture, not flat colour: neighbouring same-colour pixels differ across the frame.
    int edges = 0;
    for (size_t i = 2; i < image.data.size(); ++i)
        edges += std::abs(image.data[i] - image.data[i - 2]) > 8;
    EXPECT_GT(edges, 500);
    EXPECT_EQ(messages[1].topic, "/camera/camera_info");
    const auto& info = *std::get<std::shared_ptr<const core::CameraInfo>>(messages[1].payload);
    EXPECT_EQ(info.header.stamp, image.header.stamp);
    EXPECT_EQ(info.k[0], 100);
    EXPECT_EQ(info.distortionModel, "plumb_bob");
}

TEST(DeviceFactory, BuildsEveryDeviceOfTheSimulatedRig) {
    const auto rig = core::loadRigDescription(LIVGM_SOURCE_DIR "/hw/rigs/sim.yaml");
    ASSERT_TRUE(rig.isOk());
    sync::ClockBoard clocks;
    const auto devices = createDevices(rig.value(), DeviceMode::Live, {}, nullptr, &clocks);
    ASSERT_TRUE(devices.isOk()) << devices.status().message();
    // The simulated Avia, CAN IMU and camera come before their drivers, so they answer when the
    // drivers open them.
    std::vector<std::string> names;
    for (const auto& d : devices.value()) names.push_back(d->name());
    EXPECT_EQ(names, (std::vector<std::string>{"avia-sim", "avia", "imu-sim", "imu", "camera-sim", "camera"}));
}

}  // namespace livgm::drivers::sim
