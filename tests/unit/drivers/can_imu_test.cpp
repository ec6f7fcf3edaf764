// The CAN IMU: the Bosch MM7.10 preset against frames built byte by byte from the layout in
// shared/notes/camera-l515-can-sync.md §4, and the canimu driver reading a fake CAN bus (a
// socketpair carrying struct can_frame as CAN_RAW does) with the faults of a field rig.
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <unistd.h>

#include <cmath>
#include <thread>

#include "livgm/sync/min_delay_clock.hpp"
#include "../../../drivers/canimu/bosch_mm_protocol.hpp"
#include "../../../drivers/canimu/can_imu.hpp"
#include "../../../drivers/canimu/fake_can_bus.hpp"
#include "../../../drivers/canimu/socketcan_transport.hpp"
#include "../../../drivers/sim/sim_can_imu.hpp"

namespace livgm::drivers::canimu {
namespace {

using namespace std::chrono_literals;

// A frame of the MM7.10 layout: channel raws at bytes 0–1 and 4–5, status nibbles, counter.
can_frame mm7Frame(uint32_t id, uint16_t rateRaw, uint16_t accelRaw, uint8_t counter,
                   uint8_t status = 0, uint8_t byte3 = 0) {
    can_frame f{};
    f.can_id = id;
    f.len = 8;
    f.data[0] = rateRaw & 0xFF, f.data[1] = rateRaw >> 8;
    f.data[2] = static_cast<uint8_t>(status << 4);
    f.data[3] = byte3;
    f.data[4] = accelRaw & 0xFF, f.data[5] = accelRaw >> 8;
    f.data[6] = static_cast<uint8_t>((status << 4) | (counter & 0x0F));
    f.data[7] = 0xA5;  // a CRC nobody checks
    return f;
}

TEST(BoschMm7, DecodesTheThreeFramesOfOneCounterInSiUnitsOfTheNotes) {
    BoschMmProtocol p{BoschMmLayout{}};
    CanImuChannels s;
    // 0.005 °/s per digit from −163.84; 0.000127465 g per digit from −4.1768.
    EXPECT_EQ(p.accept(mm7Frame(0x174, 32768 + 1000, 32768, 3, 0, 85), 100, s), FrameOutcome::Partial);
    EXPECT_EQ(p.accept(mm7Frame(0x178, 32768 - 200, 32768 + 7845, 3), 200, s), FrameOutcome::Partial);
    ASSERT_EQ(p.accept(mm7Frame(0x17C, 32768, 32768 + 7845, 3), 300, s), FrameOutcome::Sample);
    EXPECT_NEAR(s.yawDegS, 32768 * 0.005 - 163.84 + 5.0, 1e-9);
    EXPECT_NEAR(s.rollDegS, -1.0, 1e-9);
    EXPECT_NEAR(s.pitchDegS, 0.0, 1e-9);
    EXPECT_NEAR(s.axG, 32768 * 0.000127465 - 4.1768 + 7845 * 0.000127465, 1e-9);
    EXPECT_NEAR(s.azG, s.axG, 1e-12);
    EXPECT_NEAR(s.temperatureC, 35.0, 1e-9);  // byte 3 = °C + 50
    EXPECT_EQ(s.counter, 3);
    EXPECT_EQ(s.firstFrameNs, 100);
    EXPECT_EQ(s.lastFrameNs, 300);
    EXPECT_EQ(s.status, 0);
}

TEST(BoschMm7, ASampleIsNeverHalfFilled) {
    BoschMmProtocol p{BoschMmLayout{}};
    CanImuChannels s;
    // TX2 without its TX1, a counter that changes mid-sample, a short frame, a TX1 cut short.
    EXPECT_EQ(p.accept(mm7Frame(0x178, 1, 1, 0), 0, s), FrameOutcome::Incomplete);
    EXPECT_EQ(p.accept(mm7Frame(0x174, 1, 1, 4), 0, s), FrameOutcome::Partial);
    EXPECT_EQ(p.accept(mm7Frame(0x178, 1, 1, 5), 0, s), FrameOutcome::Incomplete);
    EXPECT_EQ(p.accept(mm7Frame(0x17C, 1, 1, 5), 0, s), FrameOutcome::Discarded) << "the same lost sample";
    EXPECT_EQ(p.accept(mm7Frame(0x174, 1, 1, 6), 0, s), FrameOutcome::Partial);
    can_frame shortFrame = mm7Frame(0x178, 1, 1, 6);
    shortFrame.len = 6;
    EXPECT_EQ(p.accept(shortFrame, 0, s), FrameOutcome::WrongLength);
    EXPECT_EQ(p.accept(mm7Frame(0x17C, 1, 1, 6), 0, s), FrameOutcome::Discarded);
    EXPECT_EQ(p.accept(mm7Frame(0x174, 1, 1, 7), 0, s), FrameOutcome::Partial);
    EXPECT_EQ(p.accept(mm7Frame(0x174, 1, 1, 8), 0, s), FrameOutcome::Incomplete) << "TX1 again: the first is lost";
    EXPECT_EQ(p.accept(mm7Frame(0x178, 1, 1, 8), 0, s), FrameOutcome::Partial);
    EXPECT_EQ(p.accept(mm7Frame(0x17C, 1, 1, 8), 0, s), FrameOutcome::Sample);
    // Another ID, an extended frame with the same number: not the sensor's.
    EXPECT_EQ(p.accept(mm7Frame(0x175, 1, 1, 8), 0, s), FrameOutcome::UnknownId);
    EXPECT_EQ(p.accept(mm7Frame(0x174 | CAN_EFF_FLAG, 1, 1, 8), 0, s), FrameOutcome::UnknownId);
    // Raw zeros, as the sensor sends while it starts, are no sample.
    EXPECT_EQ(p.accept(mm7Frame(0x174, 0, 0, 0), 0, s), FrameOutcome::Partial);
    EXPECT_EQ(p.accept(mm7Frame(0x178, 0, 0, 0), 0, s), FrameOutcome::Partial);
    EXPECT_EQ(p.accept(mm7Frame(0x17C, 0, 0, 0), 0, s), FrameOutcome::AllZero);
}

TEST(BoschMm7, StatusNibblesAndTheInvalidTemperatureAreDecoded) {
    BoschMmProtocol p{BoschMmLayout{}};
    CanImuChannels s;
    (void)p.accept(mm7Frame(0x174, 32768, 32768, 9, kImuInitialising, 0xFF), 0, s);
    (void)p.accept(mm7Frame(0x178, 32768, 32768, 9), 0, s);
    ASSERT_EQ(p.accept(mm7Frame(0x17C, 32768, 32768, 9, kImuSignalFailure), 0, s), FrameOutcome::Sample);
    EXPECT_EQ(s.status, kImuInitialising | kImuSignalFailure);
    EXPECT_TRUE(std::isnan(s.temperatureC)) << "0xFF: below -50 °C or the sensor's CRC error";
}

TEST(BoschMm7, TheSimulatorsEncoderIsTheDecodersInverseToOneDigit) {
    const BoschMmLayout layout;
    CanImuChannels in;
    in.rollDegS = -12.345, in.pitchDegS = 100.0, in.yawDegS = 0.01;
    in.axG = 0.5, in.ayG = -1.25, in.azG = 3.9, in.temperatureC = 41;
    BoschMmProtocol p{layout};
    CanImuChannels out;
    const auto frames = encodeBoschMm(layout, in, 11);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(frames[i].can_id, layout.ids[i]);
    (void)p.accept(frames[0], 0, out);
    (void)p.accept(frames[1], 0, out);
    ASSERT_EQ(p.accept(frames[2], 0, out), FrameOutcome::Sample);
    EXPECT_NEAR(out.rollDegS, in.rollDegS, 0.0025);
    EXPECT_NEAR(out.pitchDegS, in.pitchDegS, 0.0025);
    EXPECT_NEAR(out.yawDegS, in.yawDegS, 0.0025);
    EXPECT_NEAR(out.azG, in.azG, 0.0000640);
    EXPECT_NEAR(out.temperatureC, 41, 1e-9);
    EXPECT_EQ(out.counter, 11);
    // Beyond the sensor's ±163.84 °/s the value saturates, as the sensor's does.
    in.yawDegS = 500;
    (void)p.accept(encodeBoschMm(layout, in, 12)[0], 0, out);
    (void)p.accept(encodeBoschMm(layout, in, 12)[1], 0, out);
    ASSERT_EQ(p.accept(encodeBoschMm(layout, in, 12)[2], 0, out), FrameOutcome::Sample);
    EXPECT_NEAR(out.yawDegS, 163.835, 1e-9);
}

TEST(FakeCanBus, FiltersAsCanRawDoesAndTimestampsEveryFrame) {
    auto bus = FakeCanBus::create("vcan-test").value();
    auto t = bus->transport();
    ASSERT_TRUE(t->setFilters({{0x174, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG}}, CAN_ERR_BUSOFF).isOk());
    const int64_t before = core::rigNow().nanoseconds();
    ASSERT_TRUE(bus->send(mm7Frame(0x175, 1, 1, 0)).isOk());                 // another ID
    ASSERT_TRUE(bus->send(mm7Frame(0x174 | CAN_EFF_FLAG, 1, 1, 0)).isOk());  // extended
    ASSERT_TRUE(bus->sendError(CAN_ERR_CRTL).isOk());                        // a class not asked for
    ASSERT_TRUE(bus->send(mm7Frame(0x174, 7, 1, 0)).isOk());
    ASSERT_TRUE(bus->sendError(CAN_ERR_BUSOFF).isOk());
    auto first = t->receive();
    ASSERT_TRUE(first.isOk() && first.value());
    EXPECT_EQ(first.value()->frame.can_id, 0x174u);
    EXPECT_EQ(first.value()->frame.data[0], 7);
    EXPECT_GE(first.value()->receiveTimeNs, before);
    EXPECT_LE(first.value()->receiveTimeNs, core::rigNow().nanoseconds());
    auto second = t->receive();
    ASSERT_TRUE(second.isOk() && second.value());
    EXPECT_EQ(second.value()->frame.can_id, CAN_ERR_FLAG | CAN_ERR_BUSOFF);
    EXPECT_FALSE(t->receive().value()) << "nothing more waits";
    // A datagram that is no classic frame is an error of its own; the bus then goes on.
    const uint8_t junk[10] = {};
    ASSERT_TRUE(bus->sendRaw(junk, sizeof junk).isOk());
    EXPECT_EQ(t->receive().status().code(), core::StatusCode::Corrupt);
    bus->unplug();
    EXPECT_EQ(t->receive().status().code(), core::StatusCode::IoError);
}

TEST(SocketCan, SaysWhatIsMissingWhenTheKernelOrInterfaceIsAbsent) {
    auto opened = SocketCanTransport::open("livgmcan9");
    if (opened.isOk()) GTEST_SKIP() << "an interface livgmcan9 exists here";
    // Either no AF_CAN in this kernel (this machine) or no such interface (a rig without it).
    const std::string& why = opened.status().message();
    EXPECT_TRUE(why.find("AF_CAN") != std::string::npos || why.find("livgmcan9") != std::string::npos) << why;
    EXPECT_EQ(opened.status().code(), core::StatusCode::Unavailable);
}

// Where this machine's kernel has vcan (`ip link add dev vcan0 type vcan && ip link set vcan0
// up`), the real SocketCAN transport is tested on it as the fake is; elsewhere the test says why
// it did not run.
TEST(SocketCan, OnVcan0FiltersAndTimestampsAsTheFakeDoes) {
    auto opened = SocketCanTransport::open("vcan0");
    if (!opened.isOk()) GTEST_SKIP() << "no vcan0 here: " << opened.status().message();
    auto transport = std::move(opened).value();
    ASSERT_TRUE(transport->setFilters({{0x174, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG}}, CAN_ERR_BUSOFF).isOk());
    auto writer = SocketCanTransport::open("vcan0");
    ASSERT_TRUE(writer.isOk());
    // A second raw socket on the same interface writes; CAN_RAW loops frames back to other sockets.
    for (const auto& f : {mm7Frame(0x175, 1, 1, 0), mm7Frame(0x174, 9, 1, 0)})
        ASSERT_EQ(::write(writer.value()->fd(), &f, sizeof f), static_cast<ssize_t>(sizeof f));
    std::this_thread::sleep_for(20ms);
    auto got = transport->receive();
    ASSERT_TRUE(got.isOk() && got.value()) << "the 0x174 frame";
    EXPECT_EQ(got.value()->frame.can_id, 0x174u);
    EXPECT_GT(got.value()->receiveTimeNs, 0);
    EXPECT_FALSE(transport->receive().value()) << "0x175 is filtered out";
}

// The driver against a fake bus that the test writes on.
struct DriverOnFakeBus {
    core::ImuDescription description;
    std::shared_ptr<FakeCanBus> bus = FakeCanBus::create("can-test").value();
    core::Bus messages;
    std::shared_ptr<core::MessageQueue> queue = messages.subscribe("test", 100000);
    std::unique_ptr<CanImu> driver;
    uint8_t counter = 0;

    DriverOnFakeBus() {
        description.name = "imu";
        description.driver = "canimu";
        description.topic = "/imu/data";
        description.frameId = "imu";
        description.rateHz = 100;
        description.gyroNoise = 0.001;
        driver = std::make_unique<CanImu>(
            description, [b = bus]() -> core::Result<std::unique_ptr<CanTransport>> { return b->transport(); },
            std::make_shared<sync::MinDelayClock>());
        EXPECT_TRUE(driver->configure(messages).isOk());
        EXPECT_TRUE(driver->start().isOk());
    }
    ~DriverOnFakeBus() { (void)driver->stop(); }

    void sendSample(const CanImuChannels& c) {
        for (const auto& f : encodeBoschMm(BoschMmLayout{}, c, counter)) EXPECT_TRUE(bus->send(f).isOk());
        counter = (counter + 1) & 0x0F;
    }
    // `n` samples at the sensor's 100 Hz.
    void stream(int n, const CanImuChannels& c = level()) {
        for (int i = 0; i < n; ++i) {
            sendSample(c);
            std::this_thread::sleep_for(10ms);
        }
    }
    static CanImuChannels level() {
        CanImuChannels c;
        c.rollDegS = 10, c.pitchDegS = -20, c.yawDegS = 30, c.azG = 1, c.temperatureC = 30;
        return c;
    }
    std::vector<std::shared_ptr<const core::Imu>> samples() {
        std::vector<std::shared_ptr<const core::Imu>> out;
        while (auto m = queue->pop(0ms)) {
            if (m->topic == "/imu/data") out.push_back(std::get<std::shared_ptr<const core::Imu>>(m->payload));
            if (m->topic == "/imu/status") statuses.push_back(std::get<std::shared_ptr<const core::ImuStatus>>(m->payload));
        }
        return out;
    }
    std::vector<std::shared_ptr<const core::ImuStatus>> statuses;
    bool waitFor(const std::function<bool(const core::ImuStatus&)>& condition, std::chrono::milliseconds limit) {
        const auto end = std::chrono::steady_clock::now() + limit;
        while (std::chrono::steady_clock::now() < end) {
            if (condition(driver->status())) return true;
            std::this_thread::sleep_for(5ms);
        }
        return condition(driver->status());
    }
};

TEST(CanImuDriver, PublishesSamplesInSiUnitsOnTheRigFilesAxesAtTheSensorsPeriod) {
    DriverOnFakeBus rig;
    rig.stream(60);
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.samples >= 60; }, 1s));
    const auto samples = rig.samples();
    ASSERT_EQ(samples.size(), 60u);
    const auto& imu = *samples.back();
    // gyro_axes [-roll, pitch, yaw] in rad/s; accelerations in m/s².
    EXPECT_NEAR(imu.angularVelocity.x, -10 * M_PI / 180, 1e-4);
    EXPECT_NEAR(imu.angularVelocity.y, -20 * M_PI / 180, 1e-4);
    EXPECT_NEAR(imu.angularVelocity.z, 30 * M_PI / 180, 1e-4);
    EXPECT_NEAR(imu.linearAcceleration.z, 9.80665, 2e-3);
    EXPECT_NEAR(imu.angularVelocityCovariance[0], 0.001 * 0.001 * 100, 1e-12);
    EXPECT_EQ(imu.header.frameId, "imu");
    // The stamps follow the sensor's count: 10 ms apart however the frames were scheduled.
    for (size_t i = 31; i < samples.size(); ++i) {
        const double dt = (samples[i]->header.stamp - samples[i - 1]->header.stamp).count() * 1e-6;
        EXPECT_NEAR(dt, 10.0, 0.5) << "sample " << i;
    }
    const auto s = rig.driver->status();
    EXPECT_TRUE(s.connected);
    EXPECT_EQ(s.frames, 180u);
    EXPECT_EQ(s.incompleteSamples, 0u);
    EXPECT_EQ(s.temperatureC, 30);
}

TEST(CanImuDriver, CountsEveryFaultOnTheStatusTopicAndRecovers) {
    DriverOnFakeBus rig;
    rig.stream(10);
    // A frame with the wrong DLC: its sample is dropped, counted.
    auto frames = encodeBoschMm(BoschMmLayout{}, DriverOnFakeBus::level(), rig.counter);
    frames[1].len = 5;
    for (const auto& f : frames) ASSERT_TRUE(rig.bus->send(f).isOk());
    // An ID of another device on the bus: filtered, never seen, no harm.
    ASSERT_TRUE(rig.bus->send(mm7Frame(0x300, 1, 2, 3)).isOk());
    rig.stream(5);
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.samples >= 15; }, 1s));
    EXPECT_EQ(rig.driver->status().wrongLengthFrames, 1u);
    EXPECT_EQ(rig.driver->status().incompleteSamples, 1u);

    // A silent bus: lost after 3 periods (30 ms), back when frames return.
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return !s.connected; }, 500ms));
    EXPECT_EQ(rig.driver->status().lostLinks, 1u);
    EXPECT_NE(rig.driver->status().lastError.find("no frame for 30 ms"), std::string::npos);
    rig.stream(5);
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.connected && s.samples >= 20; }, 1s));

    // Bus-off, then the controller's restart.
    std::array<uint8_t, 8> passive{};
    passive[1] = CAN_ERR_CRTL_RX_PASSIVE;
    ASSERT_TRUE(rig.bus->sendError(CAN_ERR_CRTL, passive).isOk());
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.busState == "error-passive"; }, 500ms));
    ASSERT_TRUE(rig.bus->sendError(CAN_ERR_BUSOFF).isOk());
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.busState == "bus-off"; }, 500ms));
    EXPECT_EQ(rig.driver->status().busOffs, 1u);
    ASSERT_TRUE(rig.bus->sendError(CAN_ERR_RESTARTED).isOk());
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.busState == "error-active" && s.restarts == 1; }, 500ms));

    // A sample the sensor flags: initialising is published flagged, a failed signal dropped.
    auto flagged = DriverOnFakeBus::level();
    flagged.status = kImuInitialising;
    rig.stream(1, flagged);
    flagged.status = kImuSignalFailure;
    rig.stream(1, flagged);
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.flaggedSamples == 2; }, 500ms));

    // Unplugged while streaming: lost; plugged back in: found again on the next reopen.
    rig.stream(5);
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return s.connected; }, 500ms));
    const uint64_t lostBefore = rig.driver->status().lostLinks;
    rig.bus->unplug();
    ASSERT_TRUE(rig.waitFor([](const auto& s) { return !s.connected; }, 1s));
    EXPECT_EQ(rig.driver->status().lostLinks, lostBefore + 1);
    EXPECT_NE(rig.driver->status().lastError.find("went away"), std::string::npos) << rig.driver->status().lastError;
    ASSERT_TRUE(rig.bus->replug().isOk());
    rig.stream(150);
    EXPECT_TRUE(rig.waitFor([](const auto& s) { return s.connected; }, 1s)) << rig.driver->status().lastError;

    const auto samples = rig.samples();
    int flaggedPublished = 0;
    for (const auto& s : samples) flaggedPublished += s->angularVelocityCovariance[0] == -1;
    EXPECT_EQ(flaggedPublished, 1);
    ASSERT_FALSE(rig.statuses.empty());
    EXPECT_TRUE(std::any_of(rig.statuses.begin(), rig.statuses.end(), [](const auto& s) { return s->busState == "bus-off"; }))
        << "a bus-off is on the status topic at once";
}

TEST(SimCanImu, ChannelsInvertTheRigFilesAxisMapping) {
    core::CanImuSettings can;
    can.gyroAxes = {"-roll", "yaw", "pitch"};
    can.accelAxes = {"az", "-ax", "ay"};
    const auto c = fromImuFrame(axisMappingOf(can), {{0.1, 0.2, 0.3}, {1, 2, 3}});
    EXPECT_NEAR(c.rollDegS, -0.1 * 180 / M_PI, 1e-9);
    EXPECT_NEAR(c.yawDegS, 0.2 * 180 / M_PI, 1e-9);
    EXPECT_NEAR(c.pitchDegS, 0.3 * 180 / M_PI, 1e-9);
    EXPECT_NEAR(c.azG, 1 / 9.80665, 1e-9);
    EXPECT_NEAR(c.axG, -2 / 9.80665, 1e-9);
    EXPECT_NEAR(c.ayG, 3 / 9.80665, 1e-9);
}

}  // namespace
}  // namespace livgm::drivers::canimu
