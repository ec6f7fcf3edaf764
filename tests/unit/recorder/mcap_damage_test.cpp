// A log damaged by a crash, a power cut or a bad disk must read up to the damage, say what
// happened, and never crash the reader.
#include <gtest/gtest.h>

#include <filesystem>

#include "livgm/recorder/log_recovery.hpp"
#include "test_log.hpp"

namespace livgm::recorder {

using testing::readBack;
using testing::readFile;
using testing::tempPath;
using testing::writeFile;
using testing::writeTestLog;

TEST(McapDamage, TruncationAtAnyByteReadsAPrefixAndSaysTruncated) {
    const std::string path = tempPath("full.mcap");
    const auto written = writeTestLog(path, Compression::Zstd, 600, 8 * 1024);
    const auto bytes = readFile(path);
    const std::string cutPath = tempPath("cut.mcap");
    size_t previous = 0;
    size_t cuts = 0;
    for (size_t cut = 9; cut < bytes.size(); cut += 211) {
        writeFile(cutPath,
                  std::vector<uint8_t>(bytes.begin(), bytes.begin() + static_cast<long>(cut)));
        const auto back = readBack(cutPath);
        ASSERT_EQ(back.report.health, FileHealth::Truncated)
            << "cut at " << cut << ": " << back.report.detail;
        EXPECT_FALSE(back.report.detail.empty());
        ASSERT_LE(back.messages.size(), written.size());
        EXPECT_GE(back.messages.size(), previous) << "a longer file gave fewer messages";
        for (size_t i = 0; i < back.messages.size(); ++i)
            ASSERT_EQ(back.messages[i].data, written[i].data);
        previous = back.messages.size();
        ++cuts;
    }
    EXPECT_GT(cuts, 20u);
    EXPECT_EQ(previous, written.size());  // cut inside the summary: every message is still there
}

TEST(McapDamage, ACutInsideAChunkLosesOnlyThatChunk) {
    const std::string path = tempPath("full.mcap");
    const auto written = writeTestLog(path, Compression::None, 600, 8 * 1024);
    auto bytes = readFile(path);
    bytes.resize(bytes.size() / 2);
    writeFile(path, bytes);
    const auto back = readBack(path);
    EXPECT_EQ(back.report.health, FileHealth::Truncated);
    EXPECT_NE(back.report.detail.find("ends inside a Chunk record"), std::string::npos)
        << back.report.detail;
    // Chunks of ~8 KiB hold ~60 messages: half the file keeps all but the one cut chunk.
    EXPECT_GT(back.messages.size(), written.size() / 2 - 70);
    EXPECT_LT(back.messages.size(), written.size() / 2 + 10);
}

class McapCorruption : public ::testing::TestWithParam<Compression> {};

TEST_P(McapCorruption, AFlippedByteInAChunkIsReportedAsCorrupt) {
    const std::string path = tempPath("flipped.mcap");
    const auto written = writeTestLog(path, GetParam(), 600, 8 * 1024);
    auto bytes = readFile(path);
    bytes[bytes.size() / 2] ^= 0x5A;
    writeFile(path, bytes);
    const auto back = readBack(path);
    EXPECT_EQ(back.report.health, FileHealth::Corrupt) << back.report.detail;
    EXPECT_LT(back.messages.size(), written.size());
    EXPECT_GT(back.messages.size(), 100u);  // everything before the damage is still read
    for (size_t i = 0; i < back.messages.size(); ++i)
        ASSERT_EQ(back.messages[i].data, written[i].data);
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, McapCorruption,
                         ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4));

TEST(LogRecovery, KeepsEveryMessageOfEveryCompleteChunk) {
    const std::string path = tempPath("full.mcap");
    const auto written = writeTestLog(path, Compression::Zstd, 600, 8 * 1024);
    auto bytes = readFile(path);
    bytes.resize(bytes.size() * 2 / 3);
    const std::string cut = tempPath("cut.mcap");
    writeFile(cut, bytes);
    const auto readable = readBack(cut);
    ASSERT_EQ(readable.report.health, FileHealth::Truncated);

    const std::string out = tempPath("recovered.mcap");
    const auto report = recoverLog(cut, out);
    ASSERT_TRUE(report.isOk()) << report.status().message();
    EXPECT_TRUE(report->written);
    EXPECT_EQ(report->messages, readable.messages.size());
    const auto back = readBack(out);
    EXPECT_EQ(back.report.health, FileHealth::Complete) << back.report.detail;
    ASSERT_TRUE(back.report.statistics.has_value());
    EXPECT_EQ(back.report.statistics->messageCount, readable.messages.size());
    ASSERT_EQ(back.messages.size(), readable.messages.size());
    for (size_t i = 0; i < back.messages.size(); ++i) {
        EXPECT_EQ(back.messages[i].sequence, written[i].sequence);
        EXPECT_EQ(back.messages[i].logTime, written[i].logTime);
        ASSERT_EQ(back.messages[i].data, written[i].data);
    }
    EXPECT_EQ(back.channels.size(), 3u);
    EXPECT_EQ(back.channels[0].metadata.at("k"), "v");

    // An intact file is left alone; the output is not written.
    const std::string untouched = tempPath("untouched.mcap");
    const auto intact = recoverLog(path, untouched);
    ASSERT_TRUE(intact.isOk());
    EXPECT_FALSE(intact->written);
    EXPECT_FALSE(std::filesystem::exists(untouched));
}

// The fuzz target recovers with compression on the caller's thread; the file must be the one
// that `livgm log recover` writes with its compression threads.
TEST(LogRecovery, WritesTheSameBytesWithOrWithoutCompressionThreads) {
    const std::string path = tempPath("threads_full.mcap");
    writeTestLog(path, Compression::Zstd, 600, 8 * 1024);
    auto bytes = readFile(path);
    bytes.resize(bytes.size() * 3 / 4);
    const std::string cut = tempPath("threads_cut.mcap");
    writeFile(cut, bytes);

    const std::string threaded = tempPath("threads_2.mcap"), inline_ = tempPath("threads_0.mcap");
    const auto a = recoverLog(cut, threaded, RecoveryOptions{.compressionThreads = 2});
    const auto b = recoverLog(cut, inline_, RecoveryOptions{.compressionThreads = 0});
    ASSERT_TRUE(a.isOk() && b.isOk());
    ASSERT_GT(a->chunks, 1u);
    EXPECT_EQ(a->messages, b->messages);
    EXPECT_EQ(readFile(threaded), readFile(inline_));
}

TEST(McapDamage, EmptyAndForeignFilesAreNotMcap) {
    const std::string empty = tempPath("empty.mcap");
    writeFile(empty, {});
    auto back = readBack(empty);
    EXPECT_EQ(back.report.health, FileHealth::NotMcap);
    EXPECT_NE(back.report.detail.find("empty"), std::string::npos);

    const std::string text = tempPath("notes.txt");
    writeFile(text, {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '\n'});
    back = readBack(text);
    EXPECT_EQ(back.report.health, FileHealth::NotMcap);
    EXPECT_NE(back.report.detail.find("not an MCAP file"), std::string::npos);

    back = readBack(tempPath("missing.mcap"));
    EXPECT_EQ(back.report.health, FileHealth::NotMcap);
    EXPECT_NE(back.report.detail.find("cannot open"), std::string::npos);
}

TEST(McapDamage, HugeLengthsInAForgedRecordDoNotAllocateOrCrash) {
    const std::string path = tempPath("forged.mcap");
    writeTestLog(path, Compression::None, 30, 1024);
    auto bytes = readFile(path);
    // The first record after the magic is the Header: claim it is 2^62 bytes long.
    for (int i = 0; i < 8; ++i) bytes[9 + i] = i == 7 ? 0x40 : 0;
    writeFile(path, bytes);
    const auto back = readBack(path);
    EXPECT_EQ(back.report.health, FileHealth::Truncated);
    EXPECT_EQ(back.messages.size(), 0u);
}

}  // namespace livgm::recorder
