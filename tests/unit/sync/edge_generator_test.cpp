// SPDX-License-Identifier: MIT
// The edge generator and edge capture on the fake chip: the camera trigger and the PPS on their
// schedule, the GPRMC sentence on a pseudo-terminal after each PPS, and captured edges mapped
// from the kernel's event clock back onto rig time. Timing is asserted on the plan and on
// orders, not on how late this (shared, 2-core) machine woke.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <sched.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "livgm/sync/edge_capture.hpp"
#include "livgm/sync/edge_generator.hpp"
#include "livgm/sync/fake_gpio_chip.hpp"
#include "livgm/sync/min_delay_clock.hpp"
#include "livgm/sync/nmea.hpp"

namespace livgm::sync {
namespace {

struct Recorded {
    std::mutex mutex;
    std::vector<core::TriggerEvent> events;
    void add(const core::TriggerEvent& e) {
        std::lock_guard lock(mutex);
        events.push_back(e);
    }
    std::vector<core::TriggerEvent> of(const std::string& line, uint8_t edge) {
        std::lock_guard lock(mutex);
        std::vector<core::TriggerEvent> out;
        for (const auto& e : events)
            if (e.line == line && e.edge == edge) out.push_back(e);
        return out;
    }
};

TEST(EdgeGenerator, DrivesTriggerAndPpsOnScheduleAndSendsGprmcAfterEachPps) {
    auto chip = std::make_shared<FakeGpioChip>("gpiochip0", 32);
    int master = -1, slave = -1;
    char tty[128];
    ASSERT_EQ(openpty(&master, &slave, tty, nullptr, nullptr), 0);
    GeneratorSpec spec;
    spec.cameraTrigger = PulseTrainSpec{"camera_trigger", 17, 30, 1'000'000};
    spec.pps = PulseTrainSpec{"pps", 18, 1, 100'000'000};
    spec.gprmc = SerialSettings{tty, 9600};
    spec.realtimePriority = 0;  // as an unprivileged test
    Recorded recorded;
    EdgeGenerator generator(spec, *chip, [&](const core::TriggerEvent& e) { recorded.add(e); });
    ASSERT_TRUE(generator.start().isOk());
    std::string serial;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(2300);
    while (std::chrono::steady_clock::now() < until) {
        pollfd p{master, POLLIN, 0};
        if (poll(&p, 1, 50) == 1) {
            char buffer[256];
            const ssize_t n = read(master, buffer, sizeof buffer);
            if (n > 0) serial.append(buffer, static_cast<size_t>(n));
        }
    }
    generator.stop();

    const auto rises = recorded.of("camera_trigger", 1);
    ASSERT_GE(rises.size(), 60u);
    const PulseTrain grid(*spec.cameraTrigger);
    for (size_t i = 0; i < rises.size(); ++i) {
        // Every planned edge is on the 30 Hz grid of whole seconds, one after the other, and
        // measured after its plan.
        const int64_t n = grid.firstEdgeAtOrAfter(rises[i].rawTimeNs);
        EXPECT_EQ(grid.risingEdge(n), rises[i].rawTimeNs);
        EXPECT_GE(rises[i].header.stamp.nanoseconds(), rises[i].rawTimeNs);
        EXPECT_EQ(rises[i].sequence, i + 1);
        if (i > 0) {
            EXPECT_EQ(grid.firstEdgeAtOrAfter(rises[i - 1].rawTimeNs) + 1, n) << "edge " << i << " skipped";
        }
    }
    // The line went high and low in turn, each pulse at least its width.
    const auto toggles = chip->toggles(17);
    ASSERT_GE(toggles.size(), 2 * rises.size() - 1);
    for (size_t i = 1; i < toggles.size(); i += 2) {
        EXPECT_TRUE(toggles[i].high) << i;  // [0] is the line set low at the start
        if (i + 2 < toggles.size()) {  // the last pulse may be cut short by stop()
            EXPECT_FALSE(toggles[i + 1].high);
            EXPECT_GE(toggles[i + 1].realtimeNs - toggles[i].realtimeNs, 1'000'000 - 100'000) << i << " of " << toggles.size();
        }
    }
    // PPS on whole seconds, where the camera trigger also rises.
    const auto pps = recorded.of("pps", 1);
    ASSERT_GE(pps.size(), 2u);
    for (const auto& e : pps) {
        EXPECT_EQ(e.rawTimeNs % 1'000'000'000, 0);
        bool cameraToo = false;
        for (const auto& r : rises) cameraToo |= r.rawTimeNs == e.rawTimeNs;
        EXPECT_TRUE(cameraToo);
    }
    // One GPRMC per PPS edge (the last may still be on its way), naming that edge's second.
    size_t sentences = 0;
    for (const auto& e : pps) {
        if (serial.find(gprmcSentence(e.rawTimeNs)) != std::string::npos) ++sentences;
    }
    EXPECT_GE(sentences + 1, pps.size());
    EXPECT_GE(sentences, 1u);
    EXPECT_EQ(generator.counters().ppsEdges, pps.size());
    close(master);
    close(slave);
}

TEST(EdgeGenerator, AnOutputLineItCannotHaveIsAnErrorNamingTheLine) {
    auto chip = std::make_shared<FakeGpioChip>("gpiochip0", 8);
    auto held = chip->requestOutput(3, "someone else");
    GeneratorSpec spec;
    spec.cameraTrigger = PulseTrainSpec{"camera_trigger", 3, 10, 1'000'000};
    EdgeGenerator generator(spec, *chip, [](const core::TriggerEvent&) {});
    const auto s = generator.start();
    ASSERT_FALSE(s.isOk());
    EXPECT_NE(s.message().find("camera_trigger"), std::string::npos);
    EXPECT_NE(s.message().find("busy"), std::string::npos);
}

// sync.cpu: the generator keeps to its CPU, and what the process starts afterwards keeps off it.
TEST(EdgeGenerator, KeepsToItsOwnCpuAndTheRestKeepsOffIt) {
    if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one CPU: nothing to keep off";
    // On a thread of its own, so the test process keeps its CPUs.
    std::thread([] {
        ASSERT_TRUE(keepOffCpu(0).isOk());
        cpu_set_t mine;
        ASSERT_EQ(sched_getaffinity(0, sizeof mine, &mine), 0);
        EXPECT_FALSE(CPU_ISSET(0, &mine));
        auto chip = std::make_shared<FakeGpioChip>("gpiochip0", 8);
        GeneratorSpec spec;
        spec.cameraTrigger = PulseTrainSpec{"camera_trigger", 3, 30, 1'000'000};
        spec.realtimePriority = 0;
        spec.cpu = 0;
        std::atomic<int> edges{0};
        std::atomic<int> elsewhere{0};
        EdgeGenerator generator(spec, *chip, [&](const core::TriggerEvent& e) {
            if (e.edge != 1) return;
            ++edges;
            if (sched_getcpu() != 0) ++elsewhere;  // published from the generator's thread
        });
        ASSERT_TRUE(generator.start().isOk());
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        generator.stop();
        EXPECT_EQ(generator.counters().cpu, 0);
        EXPECT_GE(edges.load(), 5);
        EXPECT_EQ(elsewhere.load(), 0);
    }).join();
    const auto s = keepOffCpu(4096);
    ASSERT_FALSE(s.isOk());
    EXPECT_NE(s.message().find("not one this process may run on"), std::string::npos) << s.message();
}

TEST(EdgeCapture, ACapturedEdgeLandsAtTheRigTimeItHappenedAt) {
    auto chip = std::make_shared<FakeGpioChip>("gpiochip0", 32);
    chip->wire(17, 22);  // the camera's exposure-active output jumpered back to an input
    Recorded recorded;
    auto eventClock = std::make_shared<MinDelayClock>();
    EdgeCapture capture({{"exposure", 22, EdgeSelection::Rising}}, *chip, eventClock,
                        [&](const core::TriggerEvent& e) { recorded.add(e); }, CLOCK_MONOTONIC);
    ASSERT_TRUE(capture.start().isOk());
    GeneratorSpec spec;
    spec.cameraTrigger = PulseTrainSpec{"camera_trigger", 17, 20, 2'000'000};
    spec.realtimePriority = 0;
    EdgeGenerator generator(spec, *chip, [&](const core::TriggerEvent& e) { recorded.add(e); });
    ASSERT_TRUE(generator.start().isOk());
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));
    generator.stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    capture.stop();
    const auto toggles = chip->toggles(17);
    const auto captured = recorded.of("exposure", 1);
    ASSERT_GE(captured.size(), 20u);
    size_t t = 1;
    for (const auto& e : captured) {
        EXPECT_FALSE(e.generated);
        // The event's raw time is the toggle's monotonic time; its stamp, that moment's realtime.
        while (t < toggles.size() && !(toggles[t].high && toggles[t].monotonicNs == e.rawTimeNs)) ++t;
        ASSERT_LT(t, toggles.size()) << "no toggle for the event of sequence " << e.sequence;
        EXPECT_NEAR(static_cast<double>(e.header.stamp.nanoseconds()), static_cast<double>(toggles[t].realtimeNs), 50'000);
    }
    EXPECT_EQ(capture.captured(), captured.size());
}

}  // namespace
}  // namespace livgm::sync
