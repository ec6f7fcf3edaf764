// The simulated MV-CA013 (drivers/sim/sim_gige_camera) through the real camera driver over
// GigE Vision on loopback: what arrives is the synthetic world rendered for the frame's stamp,
// byte for byte, and the stream keeps the rig rate.
#include <gtest/gtest.h>

#include <thread>

#include "livgm/sync/min_delay_clock.hpp"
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

TEST(SimGigeCamera, ServesTheWorldRenderedAtEachFramesStampOverGigeVision) {
    auto world = sim::World::fromDescription(core::WorldDescription{}, core::rigNow());
    ASSERT_TRUE(world.isOk()) << world.status().message();
    const auto d = simulatedCamera();
    core::Bus bus;
    sim::SimGigeCamera simulator(d, world.value());
    ASSERT_TRUE(simulator.configure(bus).isOk());
    camera::AravisCamera driver(d, std::make_shared<sync::MinDelayClock>(), nullptr);
    ASSERT_TRUE(driver.configure(bus).isOk()) << driver.lastError();
    auto queue = bus.subscribe("test", 1000);
    ASSERT_TRUE(driver.start().isOk());
    std::this_thread::sleep_for(2000ms);
    ASSERT_TRUE(driver.stop().isOk());
    std::vector<std::shared_ptr<const core::Image>> images;
    while (auto m = queue->pop(0ms)) {
        if (m->topic == "/camera/image_raw") images.push_back(std::get<std::shared_ptr<const core::Image>>(m->payload));
    }
    ASSERT_GE(images.size(), 17u);  // 20 at 10 Hz
    EXPECT_LE(images.size(), 21u);
    // The same renderer at the same stamp: the frame crossed GVCP/GVSP unchanged.
    sim::SimCamera reference(d, world.value());
    for (size_t i = 0; i < images.size(); i += 5) {
        const auto expected = reference.render(images[i]->header.stamp);
        EXPECT_EQ(images[i]->encoding, "bayer_rggb8");
        EXPECT_TRUE(images[i]->data == expected->data) << "frame " << i;
    }
    EXPECT_EQ(simulator.counters().at("unrenderable"), 0u);
}

// Line0, the rig's hardware trigger: the simulated trigger line's edges fall on the rig clock's
// 100 ms grid, and each exposes one frame, stamped just after its edge (1-300 us seen on an idle
// machine; the simulated line and the fake's fill are threads, and with both cores busy
// training beside it they ran 2.5-3.9 ms late, so the bound is 20 ms: well inside the edge's
// 100 ms slot, which is what matching a frame to its edge needs).
TEST(SimGigeCamera, OnLine0EachEdgeOfTheTriggerLineExposesOneFrameOnTheRigClocksGrid) {
    auto world = sim::World::fromDescription(core::WorldDescription{}, core::rigNow());
    ASSERT_TRUE(world.isOk()) << world.status().message();
    auto d = simulatedCamera();
    d.aravis.trigger = "line0";
    core::Bus bus;
    sim::SimGigeCamera simulator(d, world.value());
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
    // (with both cores busy beside the test, seen once in a full ctest -j2) a buffer that the
    // driver counts as failed or short: never a frame lost without a count.
    const auto counted = driver.counters();
    const int64_t lost = int64_t(counted.at("failed_buffers") + counted.at("underruns"));
    EXPECT_LE(static_cast<int64_t>(phasesUs.size()) - 1, edges.back() - edges[1] + 1);
    EXPECT_EQ(static_cast<int64_t>(phasesUs.size()) - 1 + lost, edges.back() - edges[1] + 1)
        << lost << " buffers counted failed or short";
    for (size_t i = 1; i < phasesUs.size(); ++i) {
        EXPECT_LT(phasesUs[i], 20'000) << "frame " << i << " stamped " << phasesUs[i] << " us after its edge";
    }
}

}  // namespace
}  // namespace livgm::drivers
