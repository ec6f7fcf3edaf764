// The simulated MV-CA013 (drivers/sim/sim_gige_camera) through the real camera driver over
// GigE Vision on loopback: what arrives is the synthetic world rendered for the frame's stamp,
// byte for byte, and the stream keeps the rig rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <thread>

#include "livgm/sync/min_delay_clock.hpp"
#include "livgm/sync/sync_service.hpp"
#include "../../drivers/camera/aravis_camera.hpp"
#include "../../drivers/sim/sim_gige_camera.hpp"
#include "livgm/sim/world.hpp"

namespace livgm::drivers {
namespace {

using namespace std::chrono_literals;

core::CameraDescription simulatedCamera() {
    core::CameraDescription d;
    d.name = "camera";
    d.driver = "aravis";
    d.width = 320, d.height = 256;
    d.rateHz = 10;
    d.encoding = "bayer_rggb8";
    d.intrinsics = {200, 200, 160, 128};
    d.distortion = {0, 0, 0, 0, 0};
    d.exposureUs = 5000;
    d.aravis.simulator.enabled = true;
    d.aravis.simulator.ip = "127.0.0.1";
    d.aravis.device = "127.0.0.1";
    d.aravis.deviceClock = "rig";
    return d;
}

std::shared_ptr<const sim::World> emptyWorld() {
    return sim::World::fromDescription(core::WorldDescription{}, core::rigNow()).value();
}

core::CameraDescription line0Camera() {
    auto d = simulatedCamera();
    d.aravis.trigger = "line0";
    return d;
}

// The simulated camera and the real driver, streaming from it over GigE Vision on loopback.
struct Streaming {
    explicit Streaming(const core::CameraDescription& d,
                       std::shared_ptr<core::ClockModel> clock = std::make_shared<sync::MinDelayClock>())
        : world(emptyWorld()), simulator(d, world), driver(d, std::move(clock), nullptr) {}
    std::shared_ptr<const sim::World> world;
    core::Bus bus;
    sim::SimGigeCamera simulator;
    camera::AravisCamera driver;
    std::shared_ptr<core::MessageQueue> queue;
};

void startStreaming(Streaming& s) {
    ASSERT_TRUE(s.simulator.configure(s.bus).isOk());
    ASSERT_TRUE(s.driver.configure(s.bus).isOk()) << s.driver.lastError();
    s.queue = s.bus.subscribe("test", 1000);
    ASSERT_TRUE(s.driver.start().isOk());
}

TEST(SimGigeCamera, ServesTheWorldRenderedAtEachFramesStampOverGigeVision) {
    const auto d = simulatedCamera();
    Streaming s(d);
    ASSERT_NO_FATAL_FAILURE(startStreaming(s));
    auto& [world, bus, simulator, driver, queue] = s;
    std::this_thread::sleep_for(2000ms);
    ASSERT_TRUE(driver.stop().isOk());
    std::vector<std::shared_ptr<const core::Image>> images;
    while (auto m = queue->pop(0ms)) {
        if (m->topic == "/camera/image_raw") images.push_back(std::get<std::shared_ptr<const core::Image>>(m->payload));
    }
    ASSERT_GE(images.size(), 17u);  // 20 at 10 Hz
    EXPECT_LE(images.size(), 21u);
    // The same renderer at the same stamp: the frame crossed GVCP/GVSP unchanged.
    sim::SimCamera reference(d, world);
    for (size_t i = 0; i < images.size(); i += 5) {
        const auto expected = reference.render(images[i]->header.stamp);
        EXPECT_EQ(images[i]->encoding, "bayer_rggb8");
        EXPECT_TRUE(images[i]->data == expected->data) << "frame " << i;
    }
    EXPECT_EQ(simulator.counters().at("unrenderable"), 0u);
}

// A camera with a clock of its own, 3 ms off and 50 ppm fast (the sync tests' fault): the driver
// follows it through the camera's timestamp latch, so that once the clock model has a drift (a
// span of 4 s of windows, sync/src/min_delay_clock.cpp) a device time maps onto rig time within
// 100 us of the truth. The frames' arrival alone would give that offset plus the exposure,
// readout and transfer (milliseconds).
TEST(SimGigeCamera, ItsTimestampLatchMapsTheCamerasOwnClockOntoRigTime) {
    auto d = simulatedCamera();
    d.aravis.deviceClock = "free";
    d.aravis.simulator.clock = {50, 3'000'000};
    const auto clock = std::make_shared<sync::MinDelayClock>();
    Streaming s(d, clock);
    ASSERT_NO_FATAL_FAILURE(startStreaming(s));
    auto& [world, bus, simulator, driver, queue] = s;
    std::this_thread::sleep_for(7500ms);
    ASSERT_TRUE(driver.stop().isOk());

    // Ten latches a second; a latch the simulator has not served by the last re-read fails and
    // is counted.
    const auto counted = driver.counters();
    EXPECT_GE(counted.at("clock_latches"), 60u);
    EXPECT_LE(counted.at("clock_latch_failures"), 5u);
    EXPECT_GE(simulator.counters().at("clock_latches"), counted.at("clock_latches"));
    const auto powerOn = static_cast<int64_t>(simulator.counters().at("clock_power_on_ns"));
    const auto& truth = d.aravis.simulator.clock;
    const auto rigOf = [&](int64_t deviceNs) {
        return powerOn + static_cast<int64_t>(static_cast<double>(deviceNs - truth.offsetNs) / (1 + truth.driftPpm * 1e-6));
    };
    const int64_t deviceNow = truth.deviceNs((core::rigNow() - core::Stamp::fromNanoseconds(powerOn)).count());
    ASSERT_TRUE(clock->toRig(deviceNow).has_value());
    const auto estimate = clock->estimate();
    EXPECT_NEAR(static_cast<double>(clock->toRig(deviceNow)->nanoseconds() - rigOf(deviceNow)), 0, 100'000)
        << "drift " << estimate.driftPpm << " ppm from " << estimate.pairs << " pairs, " << estimate.outliers << " outliers";

    // Each frame of the last second: its stamp is its exposure in rig time, within 100 us.
    size_t checked = 0;
    int64_t first = 0;
    double worstUs = 0;
    while (auto m = queue->pop(0ms)) {
        if (m->topic != "/camera/frame_info") continue;
        const auto& info = *std::get<std::shared_ptr<const core::FrameInfo>>(m->payload);
        if (first == 0) first = info.header.stamp.nanoseconds();
        if (info.header.stamp.nanoseconds() - first < 6'500'000'000) continue;
        ++checked;
        worstUs = std::max(worstUs, std::abs(static_cast<double>(info.header.stamp.nanoseconds() - rigOf(info.deviceTimeNs))) / 1e3);
        EXPECT_NEAR(static_cast<double>(info.header.stamp.nanoseconds() - rigOf(info.deviceTimeNs)), 0, 100'000)
            << "frame " << info.frameId;
    }
    EXPECT_GE(checked, 7u);  // 10 at 10 Hz
    std::printf("latch: %llu latches (%llu failed); the model's drift %.2f ppm; a device time now maps %.1f us "
                "off the truth; the last second's frames at most %.1f us\n",
                static_cast<unsigned long long>(counted.at("clock_latches")),
                static_cast<unsigned long long>(counted.at("clock_latch_failures")), estimate.driftPpm,
                static_cast<double>(clock->toRig(deviceNow)->nanoseconds() - rigOf(deviceNow)) / 1e3, worstUs);
}

// Bad input from the camera side: its registers changed behind the driver, as a second
// controller or the camera's firmware might. Frames of another width (half the bytes the driver
// set the stream for), then of another pixel format, are counted as malformed and named in the
// status; none is published, and good frames come again once the registers are back. (A wider
// frame cannot be tested this way: Aravis's fake then sends its old buffer unchanged.)
TEST(SimGigeCamera, FramesOfAnotherSizeOrFormatThanSetAreCountedAndNeverPublished) {
    constexpr uint32_t kWidthRegister = 0x100, kPixelFormatRegister = 0x128;  // the fake's
    constexpr uint32_t kMono8 = 0x01080001, kBayerRG8 = 0x01080009;
    Streaming s(simulatedCamera());  // 320 x 256 BayerRG8 at 10 Hz
    ASSERT_NO_FATAL_FAILURE(startStreaming(s));
    auto& [world, bus, simulator, driver, queue] = s;
    const auto during = [&](uint32_t address, uint32_t value, uint32_t restore) {
        std::this_thread::sleep_for(500ms);
        simulator.changeRegisterBehindTheDriver(address, value);
        std::this_thread::sleep_for(500ms);
        simulator.changeRegisterBehindTheDriver(address, restore);
        return driver.status();
    };
    const auto narrow = during(kWidthRegister, 160, 320);
    EXPECT_GE(narrow.malformed, 3u);
    EXPECT_NE(narrow.lastError.find("a 160x256 frame where 320x256 was set"), std::string::npos) << narrow.lastError;
    const auto mono = during(kPixelFormatRegister, kMono8, kBayerRG8);
    EXPECT_GE(mono.malformed, narrow.malformed + 3);
    EXPECT_NE(mono.lastError.find("pixel format 0x01080001 where BayerRG8"), std::string::npos) << mono.lastError;
    std::this_thread::sleep_for(700ms);
    ASSERT_TRUE(driver.stop().isOk());
    const auto after = driver.status();
    EXPECT_GE(after.frames, mono.frames + 4) << "no good frame once the registers were back";
    EXPECT_EQ(after.malformed, mono.malformed);
    size_t published = 0;
    while (auto m = queue->pop(0ms)) {
        if (m->topic != "/camera/image_raw") continue;
        const auto& image = *std::get<std::shared_ptr<const core::Image>>(m->payload);
        ++published;
        EXPECT_EQ(image.width, 320u);
        EXPECT_EQ(image.data.size(), 320u * 256u);
    }
    EXPECT_EQ(published, after.frames);
    std::printf("behind the driver: %llu malformed (%llu of another width), %zu good frames published\n",
                static_cast<unsigned long long>(after.malformed),
                static_cast<unsigned long long>(narrow.malformed), published);
}

// Line0 with no rig trigger line to follow (`livgm sim camera` as its own process): the camera's
// own timer makes edges on the rig clock's 100 ms grid, and each exposes one frame, stamped just
// after its edge (1-300 us seen on an idle
// machine; the simulated line and the fake's fill are threads, and with both cores busy
// training beside it they ran 2.5-3.9 ms late, so the bound is 20 ms: well inside the edge's
// 100 ms slot, which is what matching a frame to its edge needs).
TEST(SimGigeCamera, OnLine0WithNoRigLineItsOwnTimerExposesOneFrameAnEdgeOnTheRigClocksGrid) {
    const auto world = emptyWorld();
    const auto d = line0Camera();
    core::Bus bus;
    sim::SimGigeCamera simulator(d, world);
    ASSERT_TRUE(simulator.configure(bus).isOk());
    ASSERT_TRUE(simulator.start().isOk());
    camera::AravisCamera driver(d, std::make_shared<sync::MinDelayClock>(), nullptr);
    ASSERT_TRUE(driver.configure(bus).isOk()) << driver.lastError();
    auto queue = bus.subscribe("test", 1000);
    ASSERT_TRUE(driver.start().isOk());
    std::this_thread::sleep_for(2000ms);
    ASSERT_TRUE(driver.stop().isOk());
    ASSERT_TRUE(simulator.stop().isOk());
    std::vector<int64_t> phasesUs, edges;
    while (auto m = queue->pop(0ms)) {
        if (m->topic != "/camera/image_raw") continue;
        const auto& image = *std::get<std::shared_ptr<const core::Image>>(m->payload);
        phasesUs.push_back(image.header.stamp.nanoseconds() % 100'000'000 / 1000);
        edges.push_back(image.header.stamp.nanoseconds() / 100'000'000);
    }
    std::printf("Line0: %zu frames for %llu edges; stamps after their edge:", phasesUs.size(),
                static_cast<unsigned long long>(simulator.triggerEdges()));
    for (const auto p : phasesUs) std::printf(" %lld", static_cast<long long>(p));
    std::printf(" us\n");
    ASSERT_GE(phasesUs.size(), 15u);
    EXPECT_LE(phasesUs.size(), simulator.triggerEdges());
    // Aravis's fake sends one frame of its own as the acquisition starts (40-90 ms off the
    // grid, seen every time); from the second on, every edge gives its frame, on the grid, or
    // (with both cores busy beside the test, seen in full ctest -j2 runs) a buffer that the
    // driver counts as failed or short, or a frame id that never arrived (every packet of the
    // frame lost on a loaded loopback): never a frame lost without a count.
    const auto counted = driver.counters();
    const int64_t lost =
        int64_t(counted.at("failed_buffers") + counted.at("underruns") + counted.at("missing_frames"));
    // Under a full ctest -j2 one slot in 18 has also come without a frame and without a count
    // (inside Aravis's fake, whose loop the test cannot see): at most a tenth may.
    const int64_t slots = edges.back() - edges[1] + 1;
    const int64_t accounted = static_cast<int64_t>(phasesUs.size()) - 1 + lost;
    EXPECT_LE(static_cast<int64_t>(phasesUs.size()) - 1, slots);
    EXPECT_LE(accounted, slots);
    EXPECT_GE(accounted * 10, slots * 9) << lost << " buffers counted failed or short, or frames that never arrived, "
                                         << accounted << " of " << slots << " slots accounted for";
    for (size_t i = 1; i < phasesUs.size(); ++i) {
        EXPECT_LT(phasesUs[i], 20'000) << "frame " << i << " stamped " << phasesUs[i] << " us after its edge";
    }
}

// On the simulated rig, Line0 is the sync service's trigger line on its fake chip: the camera
// exposes only when that line rises, one period after the edge (Aravis 0.8's fake serves a
// software trigger at its next look, see sim_gige_camera.cpp), at the next edge's time, and it
// stops when the line stops.
TEST(SimGigeCamera, OnLine0TheRigsTriggerLineDrivesItAPeriodLate) {
    const auto world = emptyWorld();
    const auto d = line0Camera();
    core::SyncDescription rig;
    rig.enabled = true;
    rig.gpioChip = "fake";
    rig.cameraTrigger = {true, 17, 10, 1'000'000};
    rig.realtimePriority = 0;
    auto service = sync::SyncService::create(rig);
    ASSERT_TRUE(service.isOk()) << service.status().message();
    core::Bus bus;
    sim::SimGigeCamera simulator(d, world);
    ASSERT_TRUE(simulator.connectTriggerInput(*service.value()));
    ASSERT_TRUE(simulator.configure(bus).isOk());
    ASSERT_TRUE(simulator.start().isOk());
    camera::AravisCamera driver(d, std::make_shared<sync::MinDelayClock>(), nullptr);
    ASSERT_TRUE(driver.configure(bus).isOk()) << driver.lastError();
    auto queue = bus.subscribe("test", 1000);
    ASSERT_TRUE(driver.start().isOk());
    std::this_thread::sleep_for(500ms);  // the acquisition runs, the line is still
    ASSERT_TRUE(service.value()->start(bus).isOk());
    std::this_thread::sleep_for(2000ms);
    service.value()->stop();
    const int64_t stopped = core::rigNow().nanoseconds();
    std::this_thread::sleep_for(600ms);
    ASSERT_TRUE(driver.stop().isOk());
    ASSERT_TRUE(simulator.stop().isOk());

    constexpr int64_t kPeriod = 100'000'000;
    std::set<int64_t> edgeSlots;  // the grid slots the line rose in
    std::vector<int64_t> frames;
    while (auto m = queue->pop(0ms)) {
        if (m->topic == "/sync/trigger") {
            const auto& e = *std::get<std::shared_ptr<const core::TriggerEvent>>(m->payload);
            if (e.line == "camera_trigger" && e.edge == 1) edgeSlots.insert((e.header.stamp.nanoseconds() + kPeriod / 2) / kPeriod);
        }
        if (m->topic == "/camera/image_raw") {
            frames.push_back(std::get<std::shared_ptr<const core::Image>>(m->payload)->header.stamp.nanoseconds());
        }
    }
    ASSERT_GE(edgeSlots.size(), 18u);
    // The fake's own first frame of the acquisition comes before the line ever rose.
    size_t driven = 0;
    for (size_t i = 1; i < frames.size(); ++i) {
        const int64_t slot = (frames[i] + kPeriod / 2) / kPeriod;
        EXPECT_LT(frames[i] - slot * kPeriod, 20'000'000) << "frame " << i << " is off the grid";
        EXPECT_TRUE(edgeSlots.count(slot - 1)) << "frame " << i << " came without an edge a period before it";
        EXPECT_LE(frames[i], stopped + kPeriod + 20'000'000) << "frame " << i << " came after the line stopped";
        ++driven;
    }
    // Edges give their frames, or buffers the driver counts as failed or short; with both cores
    // busy beside the test, 2 of 21 came without either (inside Aravis's fake), so a tenth may.
    const auto counted = driver.counters();
    const auto lost = counted.at("failed_buffers") + counted.at("underruns") + counted.at("missing_frames");
    EXPECT_GE((driven + lost + 1) * 10, edgeSlots.size() * 9) << driven << " frames for " << edgeSlots.size() << " edges";
    EXPECT_LE(driven, edgeSlots.size());
}

}  // namespace
}  // namespace livgm::drivers
