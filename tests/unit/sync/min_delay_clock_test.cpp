// SPDX-License-Identifier: MIT
// The clock model against a device clock whose truth is known: offset, drift, delays that are
// never negative, bursts of delay, a clock that steps or restarts.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "livgm/sync/min_delay_clock.hpp"

namespace livgm::sync {
namespace {

// A device clock 3 ms behind rig time at rig time `epoch`, running 50 ppm slow against it.
struct DriftingDevice {
    int64_t epoch = 1'797'000'000'000'000'000;
    double offsetNs = 3'000'000;
    double driftPpm = 50;
    // The device time of rig time `rigNs`.
    int64_t deviceAt(int64_t rigNs) const {
        return static_cast<int64_t>(std::llround(static_cast<double>(rigNs - epoch - offsetNs) / (1 + driftPpm * 1e-6)));
    }
    int64_t rigAt(int64_t deviceNs) const {
        return epoch + static_cast<int64_t>(std::llround(offsetNs + static_cast<double>(deviceNs) * (1 + driftPpm * 1e-6)));
    }
};

// `count` pairs `periodNs` apart from a second after the epoch, each late by lateNs(i); gives
// the last pair's device time.
template <typename Late>
int64_t observePairs(MinDelayClock& clock, const DriftingDevice& device, int count, int64_t periodNs, Late lateNs) {
    int64_t lastDevice = 0;
    for (int i = 0; i < count; ++i) {
        const int64_t rig = device.epoch + 1'000'000'000 + int64_t{i} * periodNs;
        lastDevice = device.deviceAt(rig);
        clock.observe(lastDevice, core::Stamp::fromNanoseconds(rig + lateNs(i)));
    }
    return lastDevice;
}

// The model's rig time of `deviceNs` minus the truth's.
double offsetErrorNs(const MinDelayClock& clock, const DriftingDevice& device, int64_t deviceNs) {
    const auto mapped = clock.toRig(deviceNs);
    EXPECT_TRUE(mapped.has_value());
    return mapped ? static_cast<double>(mapped->nanoseconds() - device.rigAt(deviceNs)) : 1e18;
}

TEST(MinDelayClock, FindsOffsetWithin100usAndDriftWithin1ppm) {
    const DriftingDevice device;
    MinDelayClock clock;
    std::mt19937_64 random(7);
    // Transport delay: 20 us at least, then exponential with a 400 us mean; 30 pairs a second
    // (a camera's frames) for two minutes.
    std::exponential_distribution<double> delay(1.0 / 400'000);
    const int64_t lastDevice = observePairs(clock, device, 30 * 120, 33'333'333,
                                            [&](int) { return 20'000 + static_cast<int64_t>(delay(random)); });
    const auto e = clock.estimate();
    ASSERT_TRUE(e.valid);
    EXPECT_NEAR(e.driftPpm, 50, 1.0);
    // The offset at the newest pair, against the truth there (the 20 us floor is part of it:
    // no clock model can see a delay that every pair has).
    EXPECT_NEAR(offsetErrorNs(clock, device, lastDevice), 0, 100'000);
    EXPECT_GT(e.uncertaintyNs, 0);
    EXPECT_LT(e.uncertaintyNs, 100'000);
    EXPECT_EQ(e.pairs, 3600u);
}

// Busy seconds raise every pair's delay for a while (the start of a recording, a burst of disk
// writes) by less than the outlier limit: the drift must not tilt towards them. (A least
// squares line through the windows' minima read 5.0 ppm off here; the recorded simulated rig
// showed the same, 1.2 ppm over 30 s, until the drift came from the lower envelope.)
TEST(MinDelayClock, SecondsOfRaisedDelayDoNotTiltTheDrift) {
    const DriftingDevice device;
    MinDelayClock clock;
    std::mt19937_64 random(3);
    std::exponential_distribution<double> delay(1.0 / 30'000);
    // 30 s of a LiDAR's IMU packets; the first 8 s every pair 120 us later.
    const int64_t lastDevice = observePairs(clock, device, 200 * 30, 5'000'000, [&](int i) {
        return 20'000 + (i < 200 * 8 ? 120'000 : 0) + static_cast<int64_t>(delay(random));
    });
    EXPECT_NEAR(clock.estimate().driftPpm, 50, 0.5);
    EXPECT_NEAR(offsetErrorNs(clock, device, lastDevice), 0, 30'000);
}

TEST(MinDelayClock, AWindowWhoseEveryPairWasDelayedIsRejected) {
    MinDelayClock clock;
    const int64_t rig0 = 1'797'000'000'000'000'000;
    for (int s = 0; s < 20; ++s) {
        // Second 12: the link was congested, every pair 5 ms late.
        const int64_t extra = s == 12 ? 5'000'000 : 0;
        for (int k = 0; k < 10; ++k) {
            const int64_t device = int64_t{s} * 1'000'000'000 + k * 100'000'000;
            clock.observe(device, core::Stamp::fromNanoseconds(rig0 + device + 30'000 + extra + (k % 3) * 10'000));
        }
    }
    const auto e = clock.estimate();
    EXPECT_GE(e.outliers, 1u);
    EXPECT_NEAR(e.driftPpm, 0, 0.5);
    EXPECT_NEAR(static_cast<double>(clock.toRig(19'000'000'000)->nanoseconds() - rig0 - 19'000'000'000), 30'000, 2'000);
}

TEST(MinDelayClock, ARestartOrAStepOfTheDeviceClockStartsAgain) {
    MinDelayClock clock;
    const int64_t rig0 = 1'797'000'000'000'000'000;
    for (int s = 0; s < 10; ++s) clock.observe(int64_t{s} * 1'000'000'000 + 5'000'000'000, core::Stamp::fromNanoseconds(rig0 + int64_t{s} * 1'000'000'000));
    // The device rebooted: its clock is near zero again.
    clock.observe(1'000'000, core::Stamp::fromNanoseconds(rig0 + 10'000'000'000));
    EXPECT_EQ(clock.estimate().resets, 1u);
    EXPECT_EQ(clock.toRig(1'000'000)->nanoseconds(), rig0 + 10'000'000'000);

    // A device clock that jumps forward by 2 s (set by someone) and stays there: after three
    // windows on the new offset the old line is dropped.
    MinDelayClock stepped;
    for (int s = 0; s < 30; ++s) {
        const int64_t device = int64_t{s} * 1'000'000'000 + (s >= 20 ? 2'000'000'000 : 0);
        stepped.observe(device, core::Stamp::fromNanoseconds(rig0 + int64_t{s} * 1'000'000'000));
    }
    EXPECT_GE(stepped.estimate().resets, 1u);
    const int64_t device = 29'000'000'000 + 2'000'000'000;
    EXPECT_NEAR(static_cast<double>(stepped.toRig(device)->nanoseconds() - rig0), 29e9, 1'000);
}

TEST(MinDelayClock, NothingIsMappedBeforeThFirstPair) {
    MinDelayClock clock;
    EXPECT_FALSE(clock.toRig(123).has_value());
    EXPECT_FALSE(clock.estimate().valid);
    clock.observe(1000, core::Stamp::fromNanoseconds(5000));
    EXPECT_EQ(clock.toRig(2000)->nanoseconds(), 6000);
    EXPECT_EQ(clock.estimate().uncertaintyNs, -1);  // one window: not known yet
    clock.reset();
    EXPECT_FALSE(clock.toRig(2000).has_value());
}

}  // namespace
}  // namespace livgm::sync
