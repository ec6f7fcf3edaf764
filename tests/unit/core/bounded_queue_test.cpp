#include "livgm/core/bounded_queue.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace livgm::core {

TEST(BoundedQueue, RefusesAndCountsWhenFull) {
    BoundedQueue<int> q(2);
    EXPECT_TRUE(q.tryPush(1));
    EXPECT_TRUE(q.tryPush(2));
    EXPECT_FALSE(q.tryPush(3));
    EXPECT_EQ(q.pushed(), 2u);
    EXPECT_EQ(q.dropped(), 1u);
    EXPECT_EQ(q.pop(std::chrono::milliseconds(0)).value(),
              1);  // oldest first; the newest was refused
    EXPECT_EQ(q.pop(std::chrono::milliseconds(0)).value(), 2);
}

TEST(BoundedQueue, CloseDrainsThenEnds) {
    BoundedQueue<int> q(4);
    q.tryPush(7);
    q.close();
    EXPECT_FALSE(q.tryPush(8));
    EXPECT_EQ(q.pop(std::chrono::seconds(1)).value(), 7);
    EXPECT_TRUE(q.closedAndEmpty());
    const auto start = std::chrono::steady_clock::now();
    EXPECT_FALSE(q.pop(std::chrono::seconds(5)).has_value());
    EXPECT_LT(std::chrono::steady_clock::now() - start,
              std::chrono::seconds(1));  // no waiting once closed
}

TEST(BoundedQueue, ManyProducersLoseNothingUncounted) {
    BoundedQueue<int> q(64);
    constexpr int kProducers = 4, kEach = 20000;
    uint64_t consumed = 0;
    std::thread consumer([&] {
        while (!q.closedAndEmpty()) {
            if (q.pop(std::chrono::milliseconds(10))) ++consumed;
        }
    });
    std::vector<std::thread> producers;
    for (int p = 0; p < kProducers; ++p) {
        producers.emplace_back([&] {
            for (int i = 0; i < kEach; ++i) q.tryPush(i);
        });
    }
    for (auto& t : producers) t.join();
    q.close();
    consumer.join();
    EXPECT_EQ(consumed, q.pushed());
    EXPECT_EQ(q.pushed() + q.dropped(), uint64_t{kProducers} * kEach);
}

}  // namespace livgm::core
