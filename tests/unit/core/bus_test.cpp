#include "livgm/core/bus.hpp"

#include <gtest/gtest.h>

namespace livgm::core {

Message imuMessage(int64_t ns) {
    auto imu = std::make_shared<Imu>();
    imu->header.stamp = Stamp::fromNanoseconds(ns);
    return {"/livox/imu", std::move(imu)};
}

TEST(Bus, EverySubscriberGetsItsOwnCopyOfTheStream) {
    Bus bus;
    auto fast = bus.subscribe("recorder", 100);
    auto slow = bus.subscribe("lio", 3);
    for (int i = 0; i < 10; ++i) bus.publish(imuMessage(i));
    EXPECT_EQ(bus.published(), 10u);
    EXPECT_EQ(fast->size(), 10u);
    EXPECT_EQ(slow->size(), 3u);
    const auto counters = bus.subscriberCounters();
    ASSERT_EQ(counters.size(), 2u);
    EXPECT_EQ(counters[0].name, "recorder");
    EXPECT_EQ(counters[0].dropped, 0u);
    EXPECT_EQ(counters[1].dropped, 7u);  // one slow consumer never costs the other anything
}

TEST(Bus, SubscribersShareOnePayload) {
    Bus bus;
    auto a = bus.subscribe("a", 4);
    auto b = bus.subscribe("b", 4);
    bus.publish(imuMessage(42));
    const auto ma = a->pop(std::chrono::milliseconds(0));
    const auto mb = b->pop(std::chrono::milliseconds(0));
    ASSERT_TRUE(ma && mb);
    EXPECT_EQ(std::get<std::shared_ptr<const Imu>>(ma->payload).get(),
              std::get<std::shared_ptr<const Imu>>(mb->payload).get());
    EXPECT_EQ(ma->header().stamp.nanoseconds(), 42);
}

TEST(Bus, CloseEndsEverySubscription) {
    Bus bus;
    auto q = bus.subscribe("recorder", 4);
    bus.publish(imuMessage(1));
    bus.close();
    EXPECT_TRUE(q->pop(std::chrono::milliseconds(0)).has_value());
    EXPECT_TRUE(q->closedAndEmpty());
}

}  // namespace livgm::core
