#include "livgm/recorder/recorder.hpp"

#include <gtest/gtest.h>

#include "livgm/recorder/log_summary.hpp"
#include "test_log.hpp"

namespace livgm::recorder {

TEST(Recorder, WritesEveryBusMessageWithItsTimesAndSchema) {
    core::Bus bus;
    RecorderOptions options;
    options.path = testing::tempPath("bus.mcap");
    auto recorder = Recorder::open(options, bus.subscribe("recorder", 1000));
    ASSERT_TRUE(recorder.isOk()) << recorder.status().message();
    recorder.value()->start();
    for (int i = 0; i < 50; ++i) {
        auto imu = std::make_shared<core::Imu>();
        imu->header.stamp = core::Stamp::fromNanoseconds(5'000'000'000 + i * 5'000'000);
        imu->header.receiveTime = imu->header.stamp + std::chrono::microseconds(300);
        bus.publish({"/livox/imu", std::move(imu)});
        if (i % 10 == 0) {
            auto cloud = std::make_shared<core::PointCloud>();
            cloud->header.stamp = core::Stamp::fromNanoseconds(5'000'000'000 + i * 5'000'000);
            cloud->points.resize(100);
            bus.publish({"/livox/lidar", std::move(cloud)});
        }
    }
    bus.close();
    ASSERT_TRUE(recorder.value()->finish().isOk());
    const auto counters = recorder.value()->counters();
    EXPECT_EQ(counters.messagesWritten, 55u);
    EXPECT_EQ(counters.topics.at("/livox/lidar").schema, "sensor_msgs/msg/PointCloud2");

    std::vector<MessageView> imuTimes;
    ScanCallbacks callbacks;
    std::map<uint16_t, std::string> topics;
    callbacks.onChannel = [&](const ChannelRecord& c) {
        topics[c.id] = c.topic;
        EXPECT_EQ(c.messageEncoding, "cdr");
        EXPECT_NE(c.metadata.at("offered_qos_profiles").find("reliability"), std::string::npos);
    };
    uint64_t first = 0, firstLog = 0;
    int imuCount = 0;
    callbacks.onMessage = [&](const MessageView& m) {
        if (topics[m.channelId] != "/livox/imu") return;
        if (imuCount++ == 0) first = m.publishTime, firstLog = m.logTime;
        EXPECT_EQ(m.data.size(), 316u);  // empty frame_id
    };
    const auto report = scanMcapFile(options.path, callbacks);
    EXPECT_EQ(report.health, FileHealth::Complete);
    EXPECT_EQ(imuCount, 50);
    EXPECT_EQ(first, 5'000'000'000u);     // publishTime = measurement time
    EXPECT_EQ(firstLog, 5'000'300'000u);  // logTime = receive time
}

TEST(Recorder, AnOpenFailureIsReportedNotThrown) {
    core::Bus bus;
    RecorderOptions options;
    options.path = "/nonexistent-dir/log.mcap";
    auto recorder = Recorder::open(options, bus.subscribe("recorder", 10));
    ASSERT_FALSE(recorder.isOk());
    EXPECT_NE(recorder.status().message().find("cannot create /nonexistent-dir/log.mcap"),
              std::string::npos);
}

}  // namespace livgm::recorder
