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

Message imageMessage(size_t bytes) {
    auto image = std::make_shared<Image>();
    image->data.resize(bytes);
    return {"/camera/image_raw", std::move(image)};
}

TEST(Bus, AByteBudgetBoundsMemoryAndDropsAreCountedPerTopic) {
    Bus bus;
    // Room for about three 1 MB frames, however many IMU samples are queued beside them.
    auto q = bus.subscribe("recorder", 100000, 3'300'000);
    for (int i = 0; i < 10; ++i) bus.publish(imageMessage(1'000'000));
    for (int i = 0; i < 50; ++i) bus.publish(imuMessage(i));
    const auto c = bus.subscriberCounters().at(0);
    EXPECT_LE(c.queuedBytes, 3'300'000u);
    EXPECT_EQ(c.peakQueuedBytes, c.queuedBytes);
    EXPECT_EQ(c.droppedByTopic.at("/camera/image_raw"), 7u);
    // The small messages still fit beside the frames: a camera flood does not starve the IMU.
    EXPECT_EQ(c.droppedByTopic.count("/livox/imu"), 0u);
    EXPECT_EQ(c.dropped, 7u);
    EXPECT_EQ(q->size(), 53u);
    // Draining frees the budget again.
    while (q->pop(std::chrono::milliseconds(0))) {
    }
    EXPECT_EQ(bus.subscriberCounters().at(0).queuedBytes, 0u);
    bus.publish(imageMessage(1'000'000));
    EXPECT_EQ(q->size(), 1u);
}

TEST(Bus, AMessageLargerThanTheBudgetStillPassesAnEmptyQueue) {
    Bus bus;
    auto q = bus.subscribe("recorder", 10, 1000);
    bus.publish(imageMessage(5000));
    bus.publish(imageMessage(5000));
    EXPECT_EQ(q->size(), 1u);  // the first passes, the second waits its turn and is dropped
    EXPECT_EQ(bus.subscriberCounters().at(0).dropped, 1u);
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
