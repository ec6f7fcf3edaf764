// SPDX-License-Identifier: MIT
#include "chunk_pipeline.hpp"

#include <pthread.h>

#include "byte_io.hpp"
#include "compression.hpp"
#include "crc32.hpp"

namespace livgm::recorder {

void buildChunk(ChunkJob& job, Compression compression, int zstdLevel) {
    const std::string name = compressionName(compression);
    std::vector<uint8_t>& out = job.bytes;
    out.clear();
    out.reserve(job.records.size() + job.records.size() / 64 + 1024 + job.messageIndex.size() * 64 +
                job.messages * 16);
    ByteWriter w(out);
    w.put<uint8_t>(static_cast<uint8_t>(Opcode::Chunk));
    const size_t recordLengthAt = out.size();
    w.put<uint64_t>(0);  // the record's length, once the compressed size is known
    w.put<uint64_t>(job.startTime);
    w.put<uint64_t>(job.endTime);
    w.put<uint64_t>(job.records.size());
    w.put<uint32_t>(crc32Update(0, job.records));
    w.string(name);
    const size_t compressedSizeAt = out.size();
    w.put<uint64_t>(0);
    const size_t recordsAt = out.size();
    if (auto s = compressAppend(compression, job.records, zstdLevel, out); !s.isOk()) {
        job.status = s;
        return;
    }
    const uint64_t compressedSize = out.size() - recordsAt;
    const auto patch = [&](size_t at, uint64_t value) {
        for (size_t i = 0; i < 8; ++i) out[at + i] = static_cast<uint8_t>(value >> (8 * i));
    };
    patch(recordLengthAt, 8 + 8 + 8 + 4 + 4 + name.size() + 8 + compressedSize);
    patch(compressedSizeAt, compressedSize);
    job.chunkLength = out.size();
    job.compressedSize = compressedSize;
    job.uncompressedSize = job.records.size();
    for (const auto& [channelId, entries] : job.messageIndex) {
        job.indexOffsets[channelId] = out.size();
        w.put<uint8_t>(static_cast<uint8_t>(Opcode::MessageIndex));
        w.put<uint64_t>(2 + 4 + entries.size() * 16);
        w.put<uint16_t>(channelId);
        w.put<uint32_t>(static_cast<uint32_t>(entries.size() * 16));
        for (const auto& [time, at] : entries) w.put<uint64_t>(time), w.put<uint64_t>(at);
    }
    job.bytesCrc = crc32Update(0, out);
    job.records = {};  // its memory goes back now, not when the chunk is written
}

ChunkPipeline::ChunkPipeline(int threads, Compression compression, int zstdLevel)
    : compression_(compression), zstdLevel_(zstdLevel) {
    for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

ChunkPipeline::~ChunkPipeline() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    jobReady_.notify_all();
    for (auto& w : workers_) w.join();
}

void ChunkPipeline::submit(std::unique_ptr<ChunkJob> job) {
    if (workers_.empty()) {
        buildChunk(*job, compression_, zstdLevel_);
        job->built = true;
    }
    {
        std::lock_guard lock(mutex_);
        jobs_.push_back(std::move(job));
    }
    jobReady_.notify_one();
}

void ChunkPipeline::work() {
    pthread_setname_np(pthread_self(), "chunk-compress");
    std::unique_lock lock(mutex_);
    for (;;) {
        jobReady_.wait(lock, [&] { return stopping_ || nextToBuild_ < jobs_.size(); });
        if (nextToBuild_ >= jobs_.size()) return;  // stopping, nothing left
        ChunkJob* job = jobs_[nextToBuild_++].get();
        lock.unlock();
        buildChunk(*job, compression_, zstdLevel_);
        lock.lock();
        job->built = true;
        jobBuilt_.notify_all();
    }
}

std::unique_ptr<ChunkJob> ChunkPipeline::takeOldest(bool wait) {
    std::unique_lock lock(mutex_);
    if (jobs_.empty()) return nullptr;
    if (wait) jobBuilt_.wait(lock, [&] { return jobs_.front()->built; });
    if (!jobs_.front()->built) return nullptr;
    auto job = std::move(jobs_.front());
    jobs_.pop_front();
    if (nextToBuild_ > 0) --nextToBuild_;
    return job;
}

size_t ChunkPipeline::inFlight() const {
    std::lock_guard lock(mutex_);
    return jobs_.size();
}

uint64_t ChunkPipeline::messagesInFlight() const {
    std::lock_guard lock(mutex_);
    uint64_t n = 0;
    for (const auto& j : jobs_) n += j->messages;
    return n;
}

uint64_t ChunkPipeline::bytesInFlight() const {
    std::lock_guard lock(mutex_);
    uint64_t n = 0;
    for (const auto& j : jobs_) n += j->built ? j->bytes.size() : j->records.size();
    return n;
}

}  // namespace livgm::recorder
