// SPDX-License-Identifier: MIT
// LogWriter: core messages into an MCAP log with ROS 2 schemas, one channel per topic. The
// recording service drives it from its thread; offline tools (the synthetic world) call it
// directly.
#pragma once

#include <map>
#include <string>

#include "livgm/core/messages.hpp"
#include "livgm/core/status.hpp"
#include "livgm/recorder/mcap_writer.hpp"

namespace livgm::recorder {

struct TopicCounters {
    std::string schema;
    uint64_t messages = 0;
    uint64_t bytes = 0;
};

// Thread-bound.
class LogWriter {
public:
    core::Status open(const std::string& path, const McapWriterOptions& options);
    // Encodes the message as CDR; the first message of a topic adds its schema and channel.
    core::Status write(const core::Message& message);
    core::Status flushChunk() { return writer_.flushChunk(); }
    size_t openChunkBytes() const { return writer_.openChunkBytes(); }
    core::Status close() { return writer_.close(); }

    uint64_t bytesWritten() const { return writer_.bytesWritten(); }
    uint64_t messagesWritten() const { return writer_.messageCount(); }
    const std::map<std::string, TopicCounters>& topics() const { return topics_; }

private:
    core::Result<uint16_t> channelFor(const core::Message& message);

    McapWriter writer_;
    std::map<std::string, uint16_t> channels_;
    std::map<std::string, uint16_t> schemas_;
    std::map<uint16_t, uint32_t> sequences_;
    std::map<std::string, TopicCounters> topics_;
};

}  // namespace livgm::recorder
