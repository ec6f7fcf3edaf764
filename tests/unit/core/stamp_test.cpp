#include "livgm/core/stamp.hpp"

#include <gtest/gtest.h>

namespace livgm::core {

TEST(Stamp, SplitsIntoRosSecondsAndNanoseconds) {
    const Stamp s = Stamp::fromNanoseconds(1'700'000'000'123'456'789);
    EXPECT_EQ(s.rosSeconds(), 1'700'000'000);
    EXPECT_EQ(s.rosNanoseconds(), 123'456'789u);
}

TEST(Stamp, NegativeStampsKeepANonNegativeNanosecondPart) {
    // builtin_interfaces/Time needs 0 <= nanosec < 1e9 even before the epoch.
    const Stamp s = Stamp::fromNanoseconds(-1);
    EXPECT_EQ(s.rosSeconds(), -1);
    EXPECT_EQ(s.rosNanoseconds(), 999'999'999u);
}

TEST(Stamp, ArithmeticWithDurations) {
    const Stamp a = Stamp::fromSeconds(10.0);
    const Stamp b = a + std::chrono::milliseconds(250);
    EXPECT_EQ((b - a).count(), 250'000'000);
    EXPECT_LT(a, b);
    EXPECT_DOUBLE_EQ(b.seconds(), 10.25);
}

TEST(Stamp, RigNowIsTheRealtimeClock) {
    const auto wall = std::chrono::system_clock::now().time_since_epoch();
    const int64_t wallNs = std::chrono::duration_cast<std::chrono::nanoseconds>(wall).count();
    EXPECT_NEAR(static_cast<double>(rigNow().nanoseconds() - wallNs), 0.0, 1e8);
}

}  // namespace livgm::core
