#include <gtest/gtest.h>

#include "test_log.hpp"

namespace livgm::recorder {

using testing::readBack;
using testing::tempPath;
using testing::writeTestLog;

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTrip, EveryMessageComesBackExactlyInOrder) {
    const std::string path = tempPath("round_trip.mcap");
    const auto written = writeTestLog(path, GetParam(), 900, 16 * 1024);
    const auto back = readBack(path);
    EXPECT_EQ(back.report.health, FileHealth::Complete) << back.report.detail;
    EXPECT_EQ(back.report.profile, "ros2");
    ASSERT_EQ(back.messages.size(), written.size());
    for (size_t i = 0; i < written.size(); ++i) {
        EXPECT_EQ(back.messages[i].channelId, written[i].channelId);
        EXPECT_EQ(back.messages[i].sequence, written[i].sequence);
        EXPECT_EQ(back.messages[i].logTime, written[i].logTime);
        EXPECT_EQ(back.messages[i].publishTime, written[i].publishTime);
        ASSERT_EQ(back.messages[i].data, written[i].data) << "message " << i;
    }
    ASSERT_EQ(back.channels.size(), 3u);
    EXPECT_EQ(back.channels[1].topic, "/b");
    EXPECT_EQ(back.channels[1].metadata.at("k"), "v");
    ASSERT_EQ(back.schemas.size(), 1u);
    EXPECT_EQ(back.schemas[0].data, "uint8[] data\n");

    // The summary agrees with the data: Statistics and one Chunk Index per chunk.
    ASSERT_TRUE(back.report.statistics.has_value());
    const auto& stats = *back.report.statistics;
    EXPECT_EQ(stats.messageCount, 900u);
    EXPECT_EQ(stats.channelMessageCounts.at(1), 300u);
    EXPECT_EQ(stats.channelCount, 3u);
    EXPECT_EQ(stats.messageStartTime, written.front().logTime);
    EXPECT_EQ(stats.messageEndTime, written.back().logTime);
    EXPECT_GT(back.report.chunkCount, 3u);
    EXPECT_EQ(stats.chunkCount, back.report.chunkCount);
    EXPECT_EQ(back.report.chunkIndexCount, back.report.chunkCount);
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, McapRoundTrip,
                         ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4),
                         [](const auto& info) {
                             const std::string name = compressionName(info.param);
                             return name.empty() ? std::string("none") : name;
                         });

TEST(McapWriter, RefusesToOverwriteAnExistingFile) {
    const std::string path = tempPath("exists.mcap");
    testing::writeFile(path, {1, 2, 3});
    McapWriter writer;
    const auto s = writer.open(path, {});
    EXPECT_FALSE(s.isOk());
    EXPECT_NE(s.message().find("exists"), std::string::npos);
    EXPECT_EQ(testing::readFile(path).size(), 3u);
}

TEST(McapWriter, AnEmptyLogIsStillAValidFile) {
    const std::string path = tempPath("empty_log.mcap");
    McapWriter writer;
    ASSERT_TRUE(writer.open(path, {}).isOk());
    ASSERT_TRUE(writer.close().isOk());
    const auto back = readBack(path);
    EXPECT_EQ(back.report.health, FileHealth::Complete) << back.report.detail;
    EXPECT_EQ(back.messages.size(), 0u);
}

}  // namespace livgm::recorder
