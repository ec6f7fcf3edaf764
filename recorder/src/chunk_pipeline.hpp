// SPDX-License-Identifier: MIT
// ChunkPipeline: chunks are compressed and assembled on worker threads while the writer fills
// the next one, and come back in the order they were handed in. At the full rig's rate one
// core cannot compress as fast as the sensors produce.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "livgm/core/status.hpp"
#include "livgm/recorder/mcap_records.hpp"

namespace livgm::recorder {

// One chunk: what the writer collected, and the bytes it becomes on disk.
struct ChunkJob {
    std::vector<uint8_t> records;  // Message records, uncompressed
    std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>>
        messageIndex;  // log time, offset
    uint64_t startTime = 0;
    uint64_t endTime = 0;
    uint64_t messages = 0;

    // Filled in by buildChunk.
    std::vector<uint8_t> bytes;  // the Chunk record followed by its Message Index records
    uint64_t chunkLength = 0;    // of the Chunk record alone
    std::map<uint16_t, uint64_t> indexOffsets;  // from the start of `bytes`
    uint32_t bytesCrc = 0;                      // CRC-32 of `bytes`, for the Data End CRC
    uint64_t compressedSize = 0;
    uint64_t uncompressedSize = 0;
    core::Status status;
    bool built = false;
};

void buildChunk(ChunkJob& job, Compression compression, int zstdLevel);

// Thread-safe between the one writer thread and the workers.
class ChunkPipeline {
  public:
    // threads == 0 builds each chunk inline, in submit().
    ChunkPipeline(int threads, Compression compression, int zstdLevel);
    ~ChunkPipeline();
    ChunkPipeline(const ChunkPipeline&) = delete;
    ChunkPipeline& operator=(const ChunkPipeline&) = delete;

    void submit(std::unique_ptr<ChunkJob> job);
    // The oldest job once it is built; null when there is none, or (wait == false) when it is
    // not built yet.
    std::unique_ptr<ChunkJob> takeOldest(bool wait);
    size_t inFlight() const;
    uint64_t messagesInFlight() const;
    // What the jobs will add to the file: built ones exactly, the others uncompressed.
    uint64_t bytesInFlight() const;

  private:
    void work();

    const Compression compression_;
    const int zstdLevel_;
    mutable std::mutex mutex_;
    std::condition_variable jobReady_;
    std::condition_variable jobBuilt_;
    std::deque<std::unique_ptr<ChunkJob>> jobs_;  // in submission order
    size_t nextToBuild_ = 0;                      // index into jobs_
    bool stopping_ = false;
    std::vector<std::thread> workers_;
};

}  // namespace livgm::recorder
