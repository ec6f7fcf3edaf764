// SPDX-License-Identifier: MIT
// The parts of the MCAP format (https://mcap.dev/spec) that writer and reader share.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace livgm::recorder {

// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': both the first and the last 8 bytes of a file.
inline constexpr uint8_t kMcapMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

enum class Opcode : uint8_t {
    Header = 0x01,
    Footer = 0x02,
    Schema = 0x03,
    Channel = 0x04,
    Message = 0x05,
    Chunk = 0x06,
    MessageIndex = 0x07,
    ChunkIndex = 0x08,
    Attachment = 0x09,
    AttachmentIndex = 0x0A,
    Statistics = 0x0B,
    Metadata = 0x0C,
    MetadataIndex = 0x0D,
    SummaryOffset = 0x0E,
    DataEnd = 0x0F,
};

// Every record is opcode (1 byte) + content length (8 bytes) + content.
inline constexpr size_t kRecordPrefixSize = 9;
// Footer content: summary_start u64, summary_offset_start u64, summary_crc u32.
inline constexpr size_t kFooterContentSize = 20;

enum class Compression { None, Zstd, Lz4 };

// The registry's names: "" (none), "zstd", "lz4" (the LZ4 frame format).
const char* compressionName(Compression compression);
bool compressionFromName(const std::string& name, Compression& out);

struct SchemaRecord {
    uint16_t id = 0;
    std::string name;      // "sensor_msgs/msg/Imu"
    std::string encoding;  // "ros2msg"
    std::string data;      // the schema text
};

struct ChannelRecord {
    uint16_t id = 0;
    uint16_t schemaId = 0;
    std::string topic;
    std::string messageEncoding;  // "cdr"
    std::map<std::string, std::string> metadata;
};

// A message as the reader hands it out: `data` points into the reader's buffer and is valid
// only during the callback that receives it.
struct MessageView {
    uint16_t channelId = 0;
    uint32_t sequence = 0;
    uint64_t logTime = 0;      // receive time
    uint64_t publishTime = 0;  // measurement time (DESIGN.md §4)
    std::span<const uint8_t> data;
};

// Named string pairs (rig, calibration, software): a Metadata record in the data section, found
// through a Metadata Index in the summary.
struct MetadataRecord {
    std::string name;
    std::map<std::string, std::string> metadata;
};

struct MetadataIndexRecord {
    uint64_t offset = 0;
    uint64_t length = 0;
    std::string name;
};

struct ChunkIndexRecord {
    uint64_t messageStartTime = 0;
    uint64_t messageEndTime = 0;
    uint64_t chunkStartOffset = 0;
    uint64_t chunkLength = 0;
    std::map<uint16_t, uint64_t> messageIndexOffsets;
    uint64_t messageIndexLength = 0;
    std::string compression;
    uint64_t compressedSize = 0;
    uint64_t uncompressedSize = 0;
};

struct StatisticsRecord {
    uint64_t messageCount = 0;
    uint16_t schemaCount = 0;
    uint32_t channelCount = 0;
    uint32_t attachmentCount = 0;
    uint32_t metadataCount = 0;
    uint32_t chunkCount = 0;
    uint64_t messageStartTime = 0;
    uint64_t messageEndTime = 0;
    std::map<uint16_t, uint64_t> channelMessageCounts;
};

}  // namespace livgm::recorder
