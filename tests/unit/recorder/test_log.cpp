#include "test_log.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace livgm::recorder::testing {

std::string tempPath(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const auto dir = std::filesystem::temp_directory_path() / "livgm_tests" /
                     (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::create_directories(dir);
    const auto path = dir / name;
    std::filesystem::remove(path);
    return path.string();
}

std::vector<WrittenMessage> writeTestLog(const std::string& path, Compression compression,
                                         int count, size_t chunkSize) {
    McapWriter writer;
    McapWriterOptions options;
    options.compression = compression;
    options.chunkSize = chunkSize;
    EXPECT_TRUE(writer.open(path, options).isOk());
    const uint16_t schema = writer.addSchema("test/msg/Blob", "ros2msg", "uint8[] data\n").value();
    std::vector<uint16_t> channels;
    for (const char* topic : {"/a", "/b", "/c"}) {
        channels.push_back(writer.addChannel(topic, schema, "cdr", {{"k", "v"}}).value());
    }
    std::vector<WrittenMessage> written;
    for (int i = 0; i < count; ++i) {
        WrittenMessage m{channels[i % 3], static_cast<uint32_t>(i / 3),
                         1'000'000'000ull + i * 5'000'000ull, 999'000'000ull + i * 5'000'000ull,
                         std::vector<uint8_t>(100 + i % 50)};
        // Noise-like bytes: compression leaves the chunks about as large as the data, so byte
        // offsets in damage tests land in the data section whatever the compression.
        uint32_t state = 2166136261u ^ static_cast<uint32_t>(i);
        for (auto& byte : m.data) {
            state = state * 1664525u + 1013904223u;
            byte = static_cast<uint8_t>(state >> 24);
        }
        EXPECT_TRUE(writer.write(m.channelId, m.sequence, m.logTime, m.publishTime, m.data).isOk());
        written.push_back(std::move(m));
    }
    EXPECT_TRUE(writer.close().isOk());
    return written;
}

ReadBack readBack(const std::string& path) {
    ReadBack back;
    ScanCallbacks callbacks;
    callbacks.onSchema = [&](const SchemaRecord& s) { back.schemas.push_back(s); };
    callbacks.onChannel = [&](const ChannelRecord& c) { back.channels.push_back(c); };
    callbacks.onMessage = [&](const MessageView& m) {
        back.messages.push_back({m.channelId, m.sequence, m.logTime, m.publishTime,
                                 std::vector<uint8_t>(m.data.begin(), m.data.end())});
    };
    back.report = scanMcapFile(path, callbacks);
    return back;
}

std::vector<uint8_t> readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void writeFile(const std::string& path, const std::vector<uint8_t>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
}

}  // namespace livgm::recorder::testing
