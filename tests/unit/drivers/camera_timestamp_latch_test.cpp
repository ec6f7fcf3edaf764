// The timestamp latch's count in nanoseconds: cameras count in ticks of their own frequency,
// and some (the Hikrobot family among them) count nanoseconds since the Unix epoch, about
// 1.8e18, where a conversion through double would lose hundreds of nanoseconds.
#include <gtest/gtest.h>

#include "../../../drivers/camera/timestamp_latch.hpp"

namespace livgm::drivers::camera {

TEST(TimestampLatch, TicksBecomeNanosecondsExactlyAtAnyFrequency) {
    constexpr int64_t epochNs = 1'788'300'782'851'000'123;  // a latch of 2026, in ns
    EXPECT_EQ(ticksToNanoseconds(epochNs, 1'000'000'000), epochNs);
    // 125 MHz (8 ns a tick): the same moment in ticks.
    EXPECT_EQ(ticksToNanoseconds(epochNs / 8, 125'000'000), epochNs / 8 * 8);
    // 100 MHz, 10 ns a tick, near the top of the 64-bit count of ns.
    constexpr int64_t ticks100 = 900'000'000'000'000'001;
    EXPECT_EQ(ticksToNanoseconds(ticks100, 100'000'000), ticks100 * 10);
    // An odd frequency truncates toward zero, never rounds up into the future.
    EXPECT_EQ(ticksToNanoseconds(3, 3), 1'000'000'000);
    EXPECT_EQ(ticksToNanoseconds(2, 3), 666'666'666);
}

}  // namespace livgm::drivers::camera
