#include "livgm/recorder/log_summary.hpp"

#include <gtest/gtest.h>

#include "test_log.hpp"

namespace livgm::recorder {

TEST(LogSummary, CountsRatesStampsGapsAndBytesPerTopic) {
    const std::string path = testing::tempPath("gaps.mcap");
    McapWriter writer;
    ASSERT_TRUE(writer.open(path, {}).isOk());
    const auto schema = writer.addSchema("sensor_msgs/msg/Imu", "ros2msg", "x").value();
    const auto imu = writer.addChannel("/imu", schema, "cdr", {}).value();
    const std::vector<uint8_t> payload(10);
    // 200 Hz for 1 s, then a 0.5 s hole, then 200 Hz again.
    uint64_t t = 1'000'000'000;
    for (int i = 0; i < 201; ++i, t += 5'000'000)
        ASSERT_TRUE(writer.write(imu, i, t, t, payload).isOk());
    t += 500'000'000 - 5'000'000;
    for (int i = 0; i < 100; ++i, t += 5'000'000)
        ASSERT_TRUE(writer.write(imu, 201 + i, t, t, payload).isOk());
    ASSERT_TRUE(writer.close().isOk());

    const auto s = summarizeLog(path);
    EXPECT_EQ(s.scan.health, FileHealth::Complete);
    EXPECT_TRUE(s.statisticsMismatch.empty());
    ASSERT_EQ(s.topics.size(), 1u);
    const auto& topic = s.topics[0];
    EXPECT_EQ(topic.topic, "/imu");
    EXPECT_EQ(topic.schema, "sensor_msgs/msg/Imu");
    EXPECT_EQ(topic.messages, 301u);
    EXPECT_EQ(topic.bytes, 3010u);
    EXPECT_EQ(topic.firstStampNs, 1'000'000'000);
    EXPECT_EQ(topic.largestGapNs, 500'000'000);
    EXPECT_EQ(topic.largestGapAtNs, int64_t{2'000'000'000} + 500'000'000);
    EXPECT_NEAR(topic.rateHz(), 300 / ((topic.lastStampNs - topic.firstStampNs) * 1e-9), 1e-9);
}

}  // namespace livgm::recorder
