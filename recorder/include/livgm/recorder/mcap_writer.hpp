// SPDX-License-Identifier: MIT
// McapWriter: writes an indexed, chunked MCAP file with a full summary section.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "livgm/core/status.hpp"
#include "livgm/recorder/mcap_records.hpp"
#include "livgm/recorder/output_file.hpp"

namespace livgm::recorder {

struct ChunkJob;
class ChunkPipeline;

// When the writer asks the kernel to put the file on the storage device. A chunk in the page
// cache is lost in a power cut; a chunk that was synced is not.
enum class SyncPolicy {
    // fsync after each chunk, in the background: a power cut loses the open chunk and at
    // most the chunk whose flush was under way.
    EveryChunk,
    OnClose,  // fsync once at the end: the least disk traffic, a power cut may lose more
    Never,    // leave it to the kernel (benchmarks, throw-away logs)
};
const char* toString(SyncPolicy policy);
bool syncPolicyFromName(const std::string& name, SyncPolicy& out);

struct McapWriterOptions {
    std::string profile = "ros2";
    std::string library = "livgm";
    Compression compression = Compression::Zstd;
    // A chunk is closed when its records reach this size. Chunks are the unit a crash can
    // lose, so the recorder also closes them on a timer (flushChunk).
    size_t chunkSize = 4 * 1024 * 1024;
    int zstdLevel = 1;  // fast: the recorder must keep up with the sensors on 2 cores
    SyncPolicy sync = SyncPolicy::EveryChunk;
    // Threads that compress chunks while the next one fills (0: compress on the caller's
    // thread). A crash loses the chunks still being compressed too: a few milliseconds.
    int compressionThreads = 2;
};

// Thread-bound: one thread writes a file.
class McapWriter {
  public:
    McapWriter();
    McapWriter(const McapWriter&) = delete;
    McapWriter& operator=(const McapWriter&) = delete;
    ~McapWriter();

    core::Status open(const std::string& path, const McapWriterOptions& options);
    core::Status open(std::unique_ptr<OutputFile> file, const McapWriterOptions& options);

    // Schemas and channels are written straight into the data section, ahead of any chunk
    // that uses them, so a reader of a truncated file still knows every channel it meets.
    core::Result<uint16_t> addSchema(const std::string& name, const std::string& encoding,
                                     const std::string& data);
    core::Result<uint16_t> addChannel(const std::string& topic, uint16_t schemaId,
                                      const std::string& messageEncoding,
                                      const std::map<std::string, std::string>& metadata);

    core::Status addMetadata(const MetadataRecord& metadata);

    // The message's data is `data` followed by `more` (see encodeCdrPieces).
    core::Status write(uint16_t channelId, uint32_t sequence, uint64_t logTime,
                       uint64_t publishTime, std::span<const uint8_t> data,
                       std::span<const uint8_t> more = {});

    // Closes the open chunk (compresses it and writes it with its message indexes).
    core::Status flushChunk();
    // Writes the chunks that compression has finished, in order, without waiting for the rest:
    // a chunk is on its way to the disk as soon as it is built, not when the next one closes.
    core::Status writeBuiltChunks();
    // Bytes of messages waiting in the open chunk.
    size_t openChunkBytes() const;

    // Writes the last chunk, Data End, the summary and the footer, and closes the file.
    core::Status close();

    bool isOpen() const { return file_ != nullptr; }
    uint64_t bytesWritten() const { return offset_; }
    // Bytes on their way into the file: the open chunk and the chunks being compressed,
    // counted uncompressed until they are.
    uint64_t bytesPending() const;
    // Messages in chunks on disk, and those of the open chunk still waiting.
    uint64_t messageCount() const { return statistics_.messageCount; }
    uint64_t pendingMessages() const;
    // Messages accepted by write() whose chunk could never be written (close after a failure).
    uint64_t lostMessages() const { return lostMessages_; }

  private:
    core::Status writeChunksInOrder(size_t maxWaiting);
    core::Status writeBytes(std::span<const uint8_t> bytes);
    core::Status writeBytes(std::span<const uint8_t> bytes, uint32_t bytesCrc);
    core::Status writeChunk(ChunkJob& job);
    core::Status writeRecord(Opcode opcode, std::span<const uint8_t> content);
    core::Status finishFile(core::Status status);
    core::Status keepRoomForSummary();
    uint64_t summaryBytesAtMost() const;

    std::unique_ptr<OutputFile> file_;
    McapWriterOptions options_;
    uint64_t offset_ = 0;
    uint32_t crc_ = 0;  // of every byte written so far: Data End carries it
    std::vector<SchemaRecord> schemas_;
    std::vector<ChannelRecord> channels_;
    StatisticsRecord statistics_;
    std::vector<ChunkIndexRecord> chunkIndexes_;
    std::vector<MetadataIndexRecord> metadataIndexes_;

    std::unique_ptr<ChunkJob> open_;  // the chunk being filled
    std::unique_ptr<ChunkPipeline> pipeline_;
    uint64_t lostMessages_ = 0;
    // Schema, channel, chunk index and metadata index records as the summary will repeat them.
    uint64_t summaryRecordBytes_ = 0;
    uint64_t reservedBytes_ = 0;  // set aside on the disk for the summary (OutputFile::reserve)
    bool closing_ = false;
};

}  // namespace livgm::recorder
