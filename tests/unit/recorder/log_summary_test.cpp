#include "livgm/recorder/log_summary.hpp"

#include <gtest/gtest.h>

#include "livgm/recorder/ros2_encoding.hpp"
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

TEST(LogSummary, ACanImusLossBusOffAndDropsAreEventsOfItsDevice) {
    const std::string path = testing::tempPath("imu_status.mcap");
    McapWriter writer;
    ASSERT_TRUE(writer.open(path, {}).isOk());
    const auto schema = writer.addSchema("livgm_msgs/msg/ImuStatus", "ros2msg", "x").value();
    const auto channel = writer.addChannel("/imu/status", schema, "cdr", {}).value();
    core::ImuStatus s;
    s.device = "can0 mm7.10", s.busState = "error-active";
    uint32_t sequence = 0;
    int64_t t = 1'000'000'000;
    const auto write = [&] {
        s.header.stamp = core::Stamp::fromNanoseconds(t += 1'000'000'000);
        ASSERT_TRUE(writer.write(channel, sequence++, t, t, encodeCdr(s)).isOk());
    };
    write();                                      // waiting
    s.connected = true, write();                  // connected
    s.busState = "bus-off", s.busOffs = 1, write();
    s.busState = "error-active", s.restarts = 1, write();
    s.incompleteSamples = 3, write();
    s.connected = false, s.lostLinks = 1, s.lastError = "no frame for 30 ms", write();
    s.connected = true, write();
    s.connected = false, write();                 // the driver stopped
    ASSERT_TRUE(writer.close().isOk());

    const auto summary = summarizeLog(path);
    ASSERT_EQ(summary.devices.size(), 1u);
    const DeviceHealth& d = summary.devices[0];
    EXPECT_EQ(d.kind, "imu");
    EXPECT_EQ(d.device, "can0 mm7.10");
    EXPECT_EQ(d.reconnects, 1u);
    EXPECT_EQ(d.lostPackets, 3u);
    std::vector<std::string> events;
    for (const auto& e : d.events) events.push_back(e.what);
    EXPECT_EQ(events, (std::vector<std::string>{
                          "waiting for the IMU", "bus error-active", "connected", "BUS OFF", "bus error-active",
                          "CAN controller restarted 1 times",
                          "3 samples dropped incomplete (a frame missing or out of order)",
                          "IMU LOST: no frame for 30 ms", "connected", "disconnected: the driver stopped"}));
}

using Kind = TopicSummary::Anomaly::Kind;

TEST(StreamAnomalies, FindsGapsBackwardTimeAndRateDropsAgainstTheUsualPeriod) {
    // A 200 Hz IMU: 2 s steady, a 50 ms hole, 2 s steady, one stamp 3 ms back, 2 s steady,
    // then 3 s at 40 % of the rate (every 2.5th sample: no single step is a gap), 2 s steady.
    std::vector<int64_t> stamps;
    int64_t t = 1'000'000'000;
    const auto steady = [&](int n, int64_t step) {
        for (int i = 0; i < n; ++i) stamps.push_back(t), t += step;
    };
    steady(400, 5'000'000);
    t += 45'000'000;
    steady(400, 5'000'000);
    stamps.push_back(t - 8'000'000);  // 3 ms before the previous stamp
    steady(400, 5'000'000);
    const int64_t slowStart = t;
    steady(240, 12'500'000);
    steady(400, 5'000'000);

    TopicSummary topic;
    findAnomalies(stamps, topic);
    EXPECT_EQ(topic.usualPeriodNs, 5'000'000);
    std::vector<Kind> kinds;
    for (const auto& a : topic.anomalies) kinds.push_back(a.kind);
    ASSERT_EQ(kinds, (std::vector<Kind>{Kind::Gap, Kind::TimeBackwards, Kind::RateDrop}));
    EXPECT_EQ(topic.anomalies[0].startNs, int64_t{1'000'000'000} + 399 * int64_t{5'000'000});
    EXPECT_EQ(topic.anomalies[0].endNs - topic.anomalies[0].startNs, 50'000'000);
    EXPECT_EQ(topic.anomalies[1].startNs - topic.anomalies[1].endNs, 3'000'000);
    const auto& drop = topic.anomalies[2];
    EXPECT_NEAR(drop.rateHz, 80, 8);
    // The windows are a second long, so the stretch is found to within a second.
    EXPECT_NEAR(drop.startNs * 1e-9, slowStart * 1e-9, 1.0);
    EXPECT_NEAR((drop.endNs - drop.startNs) * 1e-9, 3.0, 1.0);
}

TEST(StreamAnomalies, ASteadyStreamHasNone) {
    std::vector<int64_t> stamps;
    for (int64_t i = 0; i < 2000; ++i) stamps.push_back(i * 5'000'000 + (i * 7919 % 13) * 100'000);
    TopicSummary topic;
    findAnomalies(stamps, topic);
    EXPECT_TRUE(topic.anomalies.empty());  // 1.2 ms of jitter is not a gap
}

TEST(StreamAnomalies, AClockThatJumpsYearsCostsNoTime) {
    // A device that was not synced at first: 1970 stamps, then 2026.
    std::vector<int64_t> stamps;
    for (int64_t i = 0; i < 500; ++i) stamps.push_back(i * 5'000'000);
    for (int64_t i = 0; i < 500; ++i)
        stamps.push_back(int64_t{1'797'000'000} * 1'000'000'000 + i * 5'000'000);
    TopicSummary topic;
    findAnomalies(stamps, topic);
    ASSERT_EQ(topic.anomalies.size(), 1u);
    EXPECT_EQ(topic.anomalies[0].kind, Kind::Gap);
}

TEST(StreamAnomalies, ListsTheFirstTwentyAndCountsTheRest) {
    std::vector<int64_t> stamps;
    int64_t t = 0;
    for (int i = 0; i <= 3000; ++i) {  // a gap after every 100th sample: 30 gaps
        stamps.push_back(t);
        t += (i % 100 == 99) ? 30'000'000 : 5'000'000;
    }
    TopicSummary topic;
    findAnomalies(stamps, topic);
    EXPECT_EQ(topic.anomalies.size(), kMaxAnomalies);
    EXPECT_EQ(topic.moreAnomalies, 30u - kMaxAnomalies);
}

}  // namespace livgm::recorder
