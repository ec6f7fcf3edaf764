// The Livox driver against the simulated Avia over real UDP sockets on loopback: bring-up,
// data, return modes, faults and reconnection, several devices at once.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "livgm/sync/min_delay_clock.hpp"
#include "../../drivers/livox/livox_lidar.hpp"
#include "../../drivers/sim/sim_avia.hpp"

namespace livgm::drivers {
namespace {

using namespace std::chrono_literals;

// Every test gets its own addresses and discovery port, so ctest may run them in parallel.
struct Addresses {
    std::string deviceIp;
    uint16_t discoveryPort;
};

Addresses addressesFor(int test) {
    return {"127.0.0." + std::to_string(20 + 2 * test), static_cast<uint16_t>(56100 + test)};
}

std::unique_ptr<SimulatedAvia> makeSim(const Addresses& a, const std::string& code,
                                       std::shared_ptr<const sim::World> world,
                                       const std::string& timeSync = "none",
                                       const std::string& ip = "") {
    SimulatedAviaSpec spec;
    spec.ip = ip.empty() ? a.deviceIp : ip;
    spec.broadcastCode = code;
    spec.discoveryPort = a.discoveryPort;
    spec.initSeconds = 0.5;
    spec.timeSync = timeSync;
    auto sim = createSimulatedAvia(spec, std::move(world));
    EXPECT_TRUE(sim.isOk()) << sim.status().message();
    core::Bus none;
    EXPECT_TRUE(sim.value()->configure(none).isOk());
    EXPECT_TRUE(sim.value()->start().isOk());
    return std::move(sim).value();
}

core::LidarDescription lidarFor(const Addresses& a, const std::string& code,
                                const std::string& prefix = "/livox",
                                const std::string& returnMode = "single") {
    core::LidarDescription d;
    d.name = "avia" + prefix;
    d.driver = "livox";
    d.topicPrefix = prefix;
    d.livox.broadcastCode = code;
    d.livox.discoveryPort = a.discoveryPort;
    d.livox.returnMode = returnMode;
    return d;
}

bool waitFor(const std::function<bool()>& condition, std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < deadline) {
        if (condition()) return true;
        std::this_thread::sleep_for(10ms);
    }
    return condition();
}

struct Collected {
    std::vector<std::shared_ptr<const core::PointCloud>> scans;
    std::vector<std::shared_ptr<const core::ScanInfo>> scanInfo;
    std::vector<std::shared_ptr<const core::Imu>> imu;
    std::vector<std::shared_ptr<const core::LidarStatus>> status;
};

Collected drain(core::MessageQueue& queue, const std::string& prefix = "/livox") {
    Collected c;
    while (auto m = queue.pop(0ms)) {
        if (m->topic == prefix + "/lidar")
            c.scans.push_back(std::get<std::shared_ptr<const core::PointCloud>>(m->payload));
        if (m->topic == prefix + "/imu")
            c.imu.push_back(std::get<std::shared_ptr<const core::Imu>>(m->payload));
        if (m->topic == prefix + "/scan_info")
            c.scanInfo.push_back(std::get<std::shared_ptr<const core::ScanInfo>>(m->payload));
        if (m->topic == prefix + "/status")
            c.status.push_back(std::get<std::shared_ptr<const core::LidarStatus>>(m->payload));
    }
    return c;
}

std::shared_ptr<const sim::World> makeWorld(const core::WorldDescription& d, core::Stamp origin) {
    auto world = sim::World::fromDescription(d, origin);
    EXPECT_TRUE(world.isOk()) << world.status().message();
    return world.value();
}

std::shared_ptr<const sim::World> walkingWorld() {
    return makeWorld(core::WorldDescription{}, core::rigNow());
}

}  // namespace

TEST(LivoxLink, BringsTheDeviceUpAndStreamsScansImuAndStatus) {
    const auto a = addressesFor(0);
    auto world = walkingWorld();
    auto sim = makeSim(a, "3JEDJ0000000001", world);
    core::Bus bus;
    auto queue = bus.subscribe("test", 100000);
    livox::LivoxLidar driver(lidarFor(a, "3JEDJ0000000001"), std::make_shared<sync::MinDelayClock>());
    ASSERT_TRUE(driver.configure(bus).isOk());
    ASSERT_TRUE(driver.start().isOk());
    ASSERT_TRUE(waitFor([&] { return driver.isStreaming(); }, 8s)) << driver.lastError();
    drain(*queue);  // from here on, a steady stream
    std::this_thread::sleep_for(1200ms);
    ASSERT_TRUE(driver.stop().isOk());
    EXPECT_FALSE(sim->sampling());  // the driver stopped sampling on its way out
    const Collected c = drain(*queue);

    ASSERT_GE(c.scans.size(), 10u);
    uint64_t lost = 0;
    // The first and last scans are partial; the ones between hold 100 ms of 240 000 points/s.
    for (size_t i = 1; i + 1 < c.scans.size(); ++i) {
        const auto& scan = *c.scans[i];
        EXPECT_NEAR(static_cast<double>(scan.points.size()), 24000, 200) << "scan " << i;
        EXPECT_EQ(scan.header.stamp.nanoseconds() % 100'000'000 < 5'000, true)
            << "scans start on the 100 ms grid";
        EXPECT_LT(scan.points.back().offsetNs, 100'000'000u);
        lost += scan.lostPackets;
    }
    EXPECT_EQ(lost, 0u);

    // Every point, put back into the world at its own time, lies on a surface (σ = 2 cm).
    std::vector<double> errors;
    const auto& scan = *c.scans[c.scans.size() / 2];
    for (size_t i = 0; i < scan.points.size(); i += 23) {
        const auto& p = scan.points[i];
        const Eigen::Vector3d v(p.x, p.y, p.z);
        const auto pose = world->poseAt(scan.header.stamp + core::Duration(p.offsetNs));
        const auto hit = world->raycast(pose.position, pose.orientation * v.normalized(), 200);
        ASSERT_TRUE(hit);
        errors.push_back(std::abs(v.norm() - hit->range));
    }
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    EXPECT_LT(errors[errors.size() / 2], 0.02);

    // IMU: 200 Hz, in m/s² (the device sends g).
    EXPECT_NEAR(static_cast<double>(c.imu.size()), 1.2 * 200, 20);
    // A walking gait bobs the rig by about ±2 m/s²; on average the IMU feels gravity.
    double sum = 0;
    for (const auto& s : c.imu) {
        const double g =
            std::hypot(s->linearAcceleration.x, s->linearAcceleration.y, s->linearAcceleration.z);
        EXPECT_NEAR(g, 9.81, 3.0);
        sum += g;
    }
    EXPECT_NEAR(sum / c.imu.size(), 9.81, 0.4);
    ASSERT_FALSE(c.status.empty());
    EXPECT_EQ(c.status.back()->device, "3JEDJ0000000001");
    EXPECT_FALSE(c.status.back()->connected);  // the last word, after stop
    EXPECT_TRUE(std::any_of(c.status.begin(), c.status.end(),
                            [](const auto& s) { return s->connected && s->workState == 1; }));
    EXPECT_EQ(driver.counters().at("malformed_datagrams"), 0u);
}

class LivoxReturnModes : public ::testing::TestWithParam<std::pair<std::string, int>> {};

TEST_P(LivoxReturnModes, ScansCarryEveryReturn) {
    const auto [mode, returns] = GetParam();
    const auto a = addressesFor(1 + returns);
    auto sim = makeSim(a, "3JEDJ000000000" + std::to_string(returns), walkingWorld());
    core::Bus bus;
    auto queue = bus.subscribe("test", 100000);
    livox::LivoxLidar driver(lidarFor(a, "", "/livox", mode), std::make_shared<sync::MinDelayClock>());
    ASSERT_TRUE(driver.configure(bus).isOk());
    ASSERT_TRUE(driver.start().isOk());
    ASSERT_TRUE(waitFor([&] { return driver.isStreaming(); }, 8s));
    drain(*queue);
    std::this_thread::sleep_for(700ms);
    ASSERT_TRUE(driver.stop().isOk());
    const auto c = drain(*queue);
    ASSERT_GE(c.scans.size(), 4u);
    for (size_t i = 1; i + 1 < c.scans.size(); ++i) {
        EXPECT_NEAR(static_cast<double>(c.scans[i]->points.size()), 24000.0 * returns,
                    300.0 * returns)
            << mode;
        EXPECT_EQ(c.scans[i]->lostPackets, 0u);
    }
    // The return number sits in tag bits 4–5.
    const auto& points = c.scans[1]->points;
    EXPECT_EQ(std::count_if(points.begin(), points.end(),
                            [&](const auto& p) { return (p.tag >> 4) == returns - 1; }),
              static_cast<long>(points.size() / returns));
}

INSTANTIATE_TEST_SUITE_P(Modes, LivoxReturnModes,
                         ::testing::Values(std::pair<std::string, int>{"single", 1},
                                           std::pair<std::string, int>{"dual", 2},
                                           std::pair<std::string, int>{"triple", 3}),
                         [](const auto& info) { return info.param.first; });

TEST(LivoxLink, ReconnectsWhenTheDeviceComesBack) {
    const auto a = addressesFor(5);
    auto world = walkingWorld();
    auto sim = makeSim(a, "3JEDJ0000000005", world);
    core::Bus bus;
    auto queue = bus.subscribe("test", 100000);
    livox::LivoxLidar driver(lidarFor(a, "3JEDJ0000000005"), std::make_shared<sync::MinDelayClock>());
    ASSERT_TRUE(driver.configure(bus).isOk());
    ASSERT_TRUE(driver.start().isOk());
    ASSERT_TRUE(waitFor([&] { return driver.isStreaming(); }, 8s));
    std::this_thread::sleep_for(300ms);
    sim.reset();  // the device dies (power cut, cable)
    ASSERT_TRUE(waitFor([&] { return driver.counters().at("reconnects") == 1; }, 6s));
    EXPECT_FALSE(driver.isStreaming());
    EXPECT_NE(driver.lastError().find("no heartbeat reply for 3 s"), std::string::npos)
        << driver.lastError();
    const auto before = drain(*queue);
    sim = makeSim(a, "3JEDJ0000000005", world);  // and comes back
    ASSERT_TRUE(waitFor([&] { return driver.isStreaming(); }, 8s));
    std::this_thread::sleep_for(400ms);
    ASSERT_TRUE(driver.stop().isOk());
    const auto after = drain(*queue);
    EXPECT_GE(before.scans.size(), 2u);
    EXPECT_GE(after.scans.size(), 3u);
    // The status topic said so: disconnected, then connected again.
    EXPECT_TRUE(std::any_of(before.status.begin(), before.status.end(),
                            [](const auto& s) { return !s->connected && s->reconnects == 1; }));
    EXPECT_TRUE(std::any_of(after.status.begin(), after.status.end(),
                            [](const auto& s) { return s->connected; }));
    // After the restart the scans carry on in time, after those from before.
    EXPECT_GT(after.scans.back()->header.stamp, before.scans.back()->header.stamp);
}

TEST(LivoxLink, GarbageAndStrangersAreCountedAndDropped) {
    const auto a = addressesFor(6);
    auto sim = makeSim(a, "3JEDJ0000000006", walkingWorld());
    core::Bus bus;
    auto queue = bus.subscribe("test", 100000);
    livox::LivoxLidar driver(lidarFor(a, "3JEDJ0000000006"), std::make_shared<sync::MinDelayClock>());
    ASSERT_TRUE(driver.configure(bus).isOk());
    ASSERT_TRUE(driver.start().isOk());
    ASSERT_TRUE(waitFor([&] { return driver.isStreaming(); }, 8s));

    // Garbage from the device's own address: bad CRCs, truncation, wrong lengths, unknown types.
    auto fromDevice = net::UdpSocket::bind({*net::parseIpv4(a.deviceIp), 0});
    auto stranger = net::UdpSocket::bind({*net::parseIpv4("127.0.0.99"), 0});
    ASSERT_TRUE(fromDevice.isOk() && stranger.isOk());
    const net::Endpoint data{0x7F000001, driver.dataPort()},
        command{0x7F000001, driver.commandPort()};
    auto frame = livox::encodeFrame({livox::FrameType::Ack, 77, 0, 3, {0, 1, 0, 0, 0, 0, 0}});
    frame[12] ^= 0xFF;  // payload byte: CRC32 no longer matches
    std::vector<uint8_t> valid = {5, 1, 1, 0, 0, 0, 0, 0, 0, 2};
    valid.resize(18 + 14 * 96, 1);
    auto truncated = std::vector<uint8_t>(valid.begin(), valid.begin() + 11);
    auto wrongLength = std::vector<uint8_t>(valid.begin(), valid.begin() + 18 + 14 * 5 + 3);
    auto unknownType = valid;
    unknownType[9] = 42;
    for (int i = 0; i < 5; ++i) {
        (void)fromDevice.value().sendTo(command, frame);
        (void)fromDevice.value().sendTo(data, truncated);
        (void)fromDevice.value().sendTo(data, wrongLength);
        (void)fromDevice.value().sendTo(data, unknownType);
        (void)stranger.value().sendTo(data, valid);
        (void)stranger.value().sendTo(command, frame);
    }
    ASSERT_TRUE(waitFor([&] { return driver.counters().at("stranger_datagrams") >= 10; }, 2s));
    std::this_thread::sleep_for(300ms);
    const auto counters = driver.counters();
    EXPECT_EQ(counters.at("crc_errors"), 5u);
    EXPECT_EQ(counters.at("unknown_data_type"), 5u);
    EXPECT_EQ(counters.at("malformed_datagrams"), 20u);
    EXPECT_EQ(counters.at("stranger_datagrams"), 10u);
    EXPECT_TRUE(driver.isStreaming());  // and the real data goes on
    const uint64_t packets = counters.at("packets");
    std::this_thread::sleep_for(200ms);
    EXPECT_GT(driver.counters().at("packets"), packets);
    ASSERT_TRUE(driver.stop().isOk());
}

TEST(LivoxLink, LostPacketsAreCountedPerScanAndNeverZeroFilled) {
    const auto a = addressesFor(9);
    auto sim = makeSim(a, "3JEDJ0000000009", walkingWorld());
    core::Bus bus;
    auto queue = bus.subscribe("test", 100000);
    livox::LivoxLidar driver(lidarFor(a, "3JEDJ0000000009"), std::make_shared<sync::MinDelayClock>());
    ASSERT_TRUE(driver.configure(bus).isOk());
    ASSERT_TRUE(driver.start().isOk());
    ASSERT_TRUE(waitFor([&] { return driver.isStreaming(); }, 8s));
    std::this_thread::sleep_for(300ms);
    sim->dropPointPackets(5);  // a lossy cable: 2 ms of points never arrive
    std::this_thread::sleep_for(600ms);
    ASSERT_TRUE(driver.stop().isOk());
    const auto c = drain(*queue);
    ASSERT_EQ(c.scanInfo.size(), c.scans.size());
    uint32_t lost = 0;
    for (size_t i = 0; i < c.scans.size(); ++i) {
        EXPECT_EQ(c.scanInfo[i]->header.stamp, c.scans[i]->header.stamp);
        EXPECT_EQ(c.scanInfo[i]->points, c.scans[i]->points.size());
        if (c.scanInfo[i]->lostPackets == 0) continue;
        lost += c.scanInfo[i]->lostPackets;
        // A scan with a hole has its lost packets' worth of points fewer: nothing was invented.
        // The hole may straddle two scans, so each is held to its own count.
        const double expected = 24000.0 - 96.0 * c.scanInfo[i]->lostPackets;
        EXPECT_NEAR(static_cast<double>(c.scans[i]->points.size()), expected, 200);
        for (const auto& p : c.scans[i]->points) ASSERT_FALSE(p.x == 0 && p.y == 0 && p.z == 0);
    }
    EXPECT_EQ(lost, 5u);
    EXPECT_EQ(driver.counters().at("lost_packets"), 5u);
    EXPECT_EQ(c.status.back()->lostPackets, 5u);
}

TEST(LivoxLink, DeviceErrorAndLostTimeSyncShowOnTheStatusTopic) {
    const auto a = addressesFor(7);
    auto sim = makeSim(a, "3JEDJ0000000007", walkingWorld(), "ptp");
    core::Bus bus;
    auto queue = bus.subscribe("test", 100000);
    livox::LivoxLidar driver(lidarFor(a, "3JEDJ0000000007"), std::make_shared<sync::MinDelayClock>());
    ASSERT_TRUE(driver.configure(bus).isOk());
    ASSERT_TRUE(driver.start().isOk());
    ASSERT_TRUE(waitFor([&] { return driver.isStreaming(); }, 8s));
    std::this_thread::sleep_for(1100ms);
    auto c = drain(*queue);
    ASSERT_FALSE(c.status.empty());
    EXPECT_EQ(c.status.back()->timeSyncSource, 1);  // PTP
    EXPECT_TRUE(c.status.back()->ptpOk);
    EXPECT_EQ(c.status.back()->timestampType, 1);
    // With PTP the packet stamps are rig time: a scan is stamped shortly before it arrives.
    const auto& scan = *c.scans.back();
    EXPECT_LT(scan.header.receiveTime - scan.header.stamp, 300ms);
    EXPECT_GT(scan.header.receiveTime - scan.header.stamp, 50ms);

    sim->setTimeSyncLost(true);
    sim->setErrorState(true);
    ASSERT_TRUE(waitFor(
        [&] {
            for (const auto& s : drain(*queue).status) {
                if (s->workState == 4 && s->timeSyncSource == 4 && s->systemStatus == 2 &&
                    s->motor == 2)
                    return true;
            }
            return false;
        },
        4s));
    EXPECT_NE(driver.lastError().find("error state"), std::string::npos);
    ASSERT_TRUE(driver.stop().isOk());
}

TEST(LivoxLink, SeveralAviasEachWithTheirCodeAndTopics) {
    const auto a = addressesFor(8);
    auto world = walkingWorld();
    auto left = makeSim(a, "3JEDJ00000000L1", world, "none", "127.0.0.40");
    auto right = makeSim(a, "3JEDJ00000000R1", world, "none", "127.0.0.41");
    core::Bus bus;
    auto queue = bus.subscribe("test", 200000);
    livox::LivoxLidar driverLeft(lidarFor(a, "3JEDJ00000000L1", "/left"), std::make_shared<sync::MinDelayClock>());
    livox::LivoxLidar driverRight(lidarFor(a, "3JEDJ00000000R1", "/right"), std::make_shared<sync::MinDelayClock>());
    for (auto* d : {&driverLeft, &driverRight})
        ASSERT_TRUE(d->configure(bus).isOk() && d->start().isOk());
    ASSERT_TRUE(waitFor([&] { return driverLeft.isStreaming() && driverRight.isStreaming(); }, 8s));
    std::this_thread::sleep_for(500ms);
    for (auto* d : {&driverLeft, &driverRight}) ASSERT_TRUE(d->stop().isOk());
    std::vector<core::Message> messages;
    while (auto m = queue->pop(0ms)) messages.push_back(*m);
    const auto count = [&](const std::string& topic) {
        return std::count_if(messages.begin(), messages.end(),
                             [&](const auto& m) { return m.topic == topic; });
    };
    EXPECT_GE(count("/left/lidar"), 3);
    EXPECT_GE(count("/right/lidar"), 3);
    for (const auto& m : messages) {
        if (m.topic == "/left/status") {
            EXPECT_EQ(std::get<std::shared_ptr<const core::LidarStatus>>(m.payload)->device,
                      "3JEDJ00000000L1");
        }
    }
    // Each driver took only its own device: nothing from the other counts as a stranger.
    EXPECT_EQ(driverLeft.counters().at("stranger_datagrams"), 0u);
    EXPECT_TRUE(left->hostConnected() && right->hostConnected());
}

}  // namespace livgm::drivers
