// Helpers for recorder tests: temporary files and a small known log.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "livgm/recorder/mcap_reader.hpp"
#include "livgm/recorder/mcap_writer.hpp"

namespace livgm::recorder::testing {

// A fresh path under the test's temporary folder; the file does not exist yet.
std::string tempPath(const std::string& name);

struct WrittenMessage {
    uint16_t channelId;
    uint32_t sequence;
    uint64_t logTime;
    uint64_t publishTime;
    std::vector<uint8_t> data;
};

// Writes `count` messages round-robin over three channels, with payloads whose bytes depend on
// the index, in chunks of about `chunkSize` bytes. Returns what it wrote.
std::vector<WrittenMessage> writeTestLog(const std::string& path, Compression compression,
                                         int count, size_t chunkSize);

// Everything a scan saw.
struct ReadBack {
    ScanReport report;
    std::vector<SchemaRecord> schemas;
    std::vector<ChannelRecord> channels;
    std::vector<WrittenMessage> messages;
};
ReadBack readBack(const std::string& path);

std::vector<uint8_t> readFile(const std::string& path);
void writeFile(const std::string& path, const std::vector<uint8_t>& bytes);

}  // namespace livgm::recorder::testing
