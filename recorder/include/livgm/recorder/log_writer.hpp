// SPDX-License-Identifier: MIT
// LogWriter: core messages into an MCAP log with ROS 2 schemas, one channel per topic. The
// recording service drives it from its thread; offline tools (the synthetic world) call it
// directly.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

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
    // `metadata` (rig, calibration, software) goes into every file this writer opens, so each
    // split file can be read on its own.
    core::Status open(const std::string& path, const McapWriterOptions& options,
                      std::vector<MetadataRecord> metadata = {});
    core::Status open(std::unique_ptr<OutputFile> file, const McapWriterOptions& options,
                      std::vector<MetadataRecord> metadata = {});
    // Closes the current file and continues in a new one. Every file gets its own schemas and
    // channels; sequence numbers run on across files, so a reader can prove nothing was lost
    // or repeated at the split.
    core::Status continueIn(std::unique_ptr<OutputFile> file);

    // Encodes the message as CDR; the first message of a topic adds its schema and channel.
    core::Status write(const core::Message& message);
    // Into the current file only.
    core::Status addMetadata(const MetadataRecord& m) { return writer_->addMetadata(m); }
    core::Status flushChunk() { return writer_->flushChunk(); }
    core::Status writeBuiltChunks() { return writer_->writeBuiltChunks(); }
    size_t openChunkBytes() const { return writer_->openChunkBytes(); }
    core::Status close() { return writer_->close(); }

    // Of the current file, and of every file.
    uint64_t bytesWritten() const { return writer_->bytesWritten(); }
    uint64_t bytesPending() const { return writer_->bytesPending(); }
    uint64_t totalBytesWritten() const { return bytesBefore_ + writer_->bytesWritten(); }
    // Of every file: accepted messages whose chunk a failing disk never took.
    uint64_t lostMessages() const { return lostBefore_ + writer_->lostMessages(); }
    // Over every file.
    uint64_t messagesWritten() const { return messagesWritten_; }
    const std::map<std::string, TopicCounters>& topics() const { return topics_; }

  private:
    core::Result<uint16_t> channelFor(const core::Message& message);
    core::Status startFile(std::unique_ptr<OutputFile> file);

    McapWriterOptions options_;
    std::vector<MetadataRecord> metadata_;
    std::unique_ptr<McapWriter> writer_ = std::make_unique<McapWriter>();
    uint64_t lostBefore_ = 0;  // of the closed files
    uint64_t bytesBefore_ = 0;
    std::map<std::string, uint16_t> channels_;  // of the current file
    std::map<std::string, uint16_t> schemas_;   // of the current file
    std::map<std::string, uint32_t> sequences_;
    std::map<std::string, TopicCounters> topics_;
    uint64_t messagesWritten_ = 0;
};

}  // namespace livgm::recorder
