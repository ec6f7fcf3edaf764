// SPDX-License-Identifier: MIT
#include "livgm/recorder/mcap_writer.hpp"

#include "byte_io.hpp"
#include "chunk_pipeline.hpp"
#include "compression.hpp"
#include "crc32.hpp"

#include <zlib.h>  // crc32_combine

namespace livgm::recorder {

using core::Result;
using core::Status;
using core::StatusCode;

namespace {

void appendRecord(std::vector<uint8_t>& out, Opcode opcode, std::span<const uint8_t> content) {
    ByteWriter w(out);
    w.put<uint8_t>(static_cast<uint8_t>(opcode));
    w.put<uint64_t>(content.size());
    w.bytes(content);
}

std::vector<uint8_t> schemaContent(const SchemaRecord& s) {
    std::vector<uint8_t> c;
    ByteWriter w(c);
    w.put<uint16_t>(s.id);
    w.string(s.name);
    w.string(s.encoding);
    w.string(s.data);  // Bytes with a u32 length: the same layout as String
    return c;
}

std::vector<uint8_t> channelContent(const ChannelRecord& ch) {
    std::vector<uint8_t> c;
    ByteWriter w(c);
    w.put<uint16_t>(ch.id);
    w.put<uint16_t>(ch.schemaId);
    w.string(ch.topic);
    w.string(ch.messageEncoding);
    w.stringMap(ch.metadata);
    return c;
}

std::vector<uint8_t> statisticsContent(const StatisticsRecord& s) {
    std::vector<uint8_t> c;
    ByteWriter w(c);
    w.put<uint64_t>(s.messageCount);
    w.put<uint16_t>(s.schemaCount);
    w.put<uint32_t>(s.channelCount);
    w.put<uint32_t>(s.attachmentCount);
    w.put<uint32_t>(s.metadataCount);
    w.put<uint32_t>(s.chunkCount);
    w.put<uint64_t>(s.messageStartTime);
    w.put<uint64_t>(s.messageEndTime);
    w.u64Map<uint16_t>(s.channelMessageCounts);
    return c;
}

std::vector<uint8_t> metadataContent(const MetadataRecord& m) {
    std::vector<uint8_t> c;
    ByteWriter w(c);
    w.string(m.name);
    w.stringMap(m.metadata);
    return c;
}

std::vector<uint8_t> metadataIndexContent(const MetadataIndexRecord& mi) {
    std::vector<uint8_t> c;
    ByteWriter w(c);
    w.put<uint64_t>(mi.offset);
    w.put<uint64_t>(mi.length);
    w.string(mi.name);
    return c;
}

std::vector<uint8_t> chunkIndexContent(const ChunkIndexRecord& ci) {
    std::vector<uint8_t> c;
    ByteWriter w(c);
    w.put<uint64_t>(ci.messageStartTime);
    w.put<uint64_t>(ci.messageEndTime);
    w.put<uint64_t>(ci.chunkStartOffset);
    w.put<uint64_t>(ci.chunkLength);
    w.u64Map<uint16_t>(ci.messageIndexOffsets);
    w.put<uint64_t>(ci.messageIndexLength);
    w.string(ci.compression);
    w.put<uint64_t>(ci.compressedSize);
    w.put<uint64_t>(ci.uncompressedSize);
    return c;
}

}  // namespace

const char* toString(SyncPolicy policy) {
    switch (policy) {
        case SyncPolicy::EveryChunk:
            return "chunk";
        case SyncPolicy::OnClose:
            return "close";
        case SyncPolicy::Never:
            return "never";
    }
    return "?";
}

bool syncPolicyFromName(const std::string& name, SyncPolicy& out) {
    for (SyncPolicy p : {SyncPolicy::EveryChunk, SyncPolicy::OnClose, SyncPolicy::Never}) {
        if (name == toString(p)) return out = p, true;
    }
    return false;
}

// A writer dropped without close() leaves what a crash would: a readable, truncated file.
McapWriter::McapWriter() = default;
McapWriter::~McapWriter() = default;

Status McapWriter::open(const std::string& path, const McapWriterOptions& options) {
    if (file_) return Status(StatusCode::Internal, "McapWriter::open called twice");
    auto file = createPosixFile(path);
    if (!file.isOk()) return file.status();
    return open(std::move(file).value(), options);
}

Status McapWriter::open(std::unique_ptr<OutputFile> file, const McapWriterOptions& options) {
    if (file_) return Status(StatusCode::Internal, "McapWriter::open called twice");
    file_ = std::move(file);
    options_ = options;
    pipeline_ = std::make_unique<ChunkPipeline>(options.compressionThreads, options.compression,
                                                options.zstdLevel);
    open_ = std::make_unique<ChunkJob>();
    if (auto s = writeBytes(kMcapMagic); !s.isOk()) return s;
    std::vector<uint8_t> header;
    ByteWriter w(header);
    w.string(options.profile);
    w.string(options.library);
    if (auto s = writeRecord(Opcode::Header, header); !s.isOk()) return s;
    return keepRoomForSummary();
}

// The summary must fit when the disk is full: on a shared disk the space that a cut-back chunk
// frees is often taken by another writer before close() needs it. So room for it is set aside
// as the file grows, twice its size so far in steps of 64 KiB (few calls), and given back only
// to write it.
Status McapWriter::keepRoomForSummary() {
    constexpr uint64_t kStep = 64 * 1024;
    const uint64_t wanted = (2 * summaryBytesAtMost() + kStep - 1) / kStep * kStep;
    // While closing, the room is about to be used: growing it could only fail a written chunk.
    if (wanted <= reservedBytes_ || closing_) return Status::ok();
    if (auto s = file_->reserve(wanted); !s.isOk()) return s;
    reservedBytes_ = wanted;
    return Status::ok();
}

uint64_t McapWriter::summaryBytesAtMost() const {
    // Beyond the records kept: Data End, the statistics (10 bytes a channel), one summary
    // offset per group and the footer, all well within the fixed part.
    constexpr uint64_t kFixed = 1024;
    return summaryRecordBytes_ + kFixed + 10 * channels_.size();
}

// All or nothing: a write that fails part-way (disk full) is cut back off the file, so the file
// still ends on a record boundary and close() can finish it with what was written before.
Status McapWriter::writeBytes(std::span<const uint8_t> bytes) {
    return writeBytes(bytes, crc32Update(0, bytes));
}

Status McapWriter::writeBytes(std::span<const uint8_t> bytes, uint32_t bytesCrc) {
    if (Status s = file_->write(bytes); !s.isOk()) {
        (void)file_->truncate(offset_);
        return s;
    }
    crc_ = static_cast<uint32_t>(crc32_combine(crc_, bytesCrc, static_cast<z_off_t>(bytes.size())));
    offset_ += bytes.size();
    return Status::ok();
}

Status McapWriter::writeRecord(Opcode opcode, std::span<const uint8_t> content) {
    std::vector<uint8_t> record;
    record.reserve(kRecordPrefixSize + content.size());
    appendRecord(record, opcode, content);
    return writeBytes(record);
}

Result<uint16_t> McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                       const std::string& data) {
    if (!file_) return Status(StatusCode::Internal, "McapWriter::addSchema before open");
    SchemaRecord schema{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
    const auto content = schemaContent(schema);
    if (auto s = writeRecord(Opcode::Schema, content); !s.isOk()) return s;
    schemas_.push_back(schema);
    summaryRecordBytes_ += kRecordPrefixSize + content.size();
    if (auto s = keepRoomForSummary(); !s.isOk()) return s;
    return schema.id;
}

Result<uint16_t> McapWriter::addChannel(const std::string& topic, uint16_t schemaId,
                                        const std::string& messageEncoding,
                                        const std::map<std::string, std::string>& metadata) {
    if (!file_) return Status(StatusCode::Internal, "McapWriter::addChannel before open");
    if (channels_.size() >= 65535)
        return Status(StatusCode::InvalidInput, "more than 65535 channels");
    ChannelRecord channel{static_cast<uint16_t>(channels_.size() + 1), schemaId, topic,
                          messageEncoding, metadata};
    const auto content = channelContent(channel);
    if (auto s = writeRecord(Opcode::Channel, content); !s.isOk()) return s;
    channels_.push_back(channel);
    statistics_.channelMessageCounts[channel.id] = 0;
    summaryRecordBytes_ += kRecordPrefixSize + content.size();
    if (auto s = keepRoomForSummary(); !s.isOk()) return s;
    return channel.id;
}

Status McapWriter::addMetadata(const MetadataRecord& metadata) {
    if (!file_) return Status(StatusCode::Internal, "McapWriter::addMetadata before open");
    const uint64_t at = offset_;
    if (auto s = writeRecord(Opcode::Metadata, metadataContent(metadata)); !s.isOk()) return s;
    metadataIndexes_.push_back({at, offset_ - at, metadata.name});
    ++statistics_.metadataCount;
    summaryRecordBytes_ += kRecordPrefixSize + metadataIndexContent(metadataIndexes_.back()).size();
    return keepRoomForSummary();
}

Status McapWriter::write(uint16_t channelId, uint32_t sequence, uint64_t logTime,
                         uint64_t publishTime, std::span<const uint8_t> data,
                         std::span<const uint8_t> more) {
    if (!file_) return Status(StatusCode::Internal, "McapWriter::write on a closed writer");
    if (channelId == 0 || channelId > channels_.size()) {
        return Status(StatusCode::Internal,
                      "write to unknown channel " + std::to_string(channelId));
    }
    // A full chunk goes out before the message joins a new one: write() either accepts the
    // message or leaves everything as it was.
    if (open_->records.size() >= options_.chunkSize) {
        if (auto s = flushChunk(); !s.isOk()) return s;
    }
    ChunkJob& chunk = *open_;
    if (chunk.messages == 0) chunk.startTime = logTime, chunk.endTime = logTime;
    chunk.startTime = std::min(chunk.startTime, logTime);
    chunk.endTime = std::max(chunk.endTime, logTime);
    chunk.messageIndex[channelId].emplace_back(logTime, chunk.records.size());

    ByteWriter w(chunk.records);
    w.put<uint8_t>(static_cast<uint8_t>(Opcode::Message));
    w.put<uint64_t>(2 + 4 + 8 + 8 + data.size() + more.size());
    w.put<uint16_t>(channelId);
    w.put<uint32_t>(sequence);
    w.put<uint64_t>(logTime);
    w.put<uint64_t>(publishTime);
    w.bytes(data);
    w.bytes(more);
    ++chunk.messages;
    return Status::ok();
}

size_t McapWriter::openChunkBytes() const { return open_ ? open_->records.size() : 0; }

uint64_t McapWriter::pendingMessages() const {
    return (open_ ? open_->messages : 0) + (pipeline_ ? pipeline_->messagesInFlight() : 0);
}

uint64_t McapWriter::bytesPending() const {
    return openChunkBytes() + (pipeline_ ? pipeline_->bytesInFlight() : 0);
}

Status McapWriter::flushChunk() {
    if (open_->messages > 0) {
        pipeline_->submit(std::move(open_));
        open_ = std::make_unique<ChunkJob>();
        open_->records.reserve(options_.chunkSize + options_.chunkSize / 4);
    }
    // Wait only when too many chunks are waiting (memory stays bounded).
    return writeChunksInOrder(static_cast<size_t>(options_.compressionThreads) + 1);
}

Status McapWriter::writeBuiltChunks() {
    if (!pipeline_) return Status::ok();
    return writeChunksInOrder(SIZE_MAX);
}

Status McapWriter::writeChunksInOrder(size_t maxWaiting) {
    // The oldest chunk first, as soon as it is built; waiting for it only while more than
    // maxWaiting chunks are in the pipeline.
    while (auto job = pipeline_->takeOldest(pipeline_->inFlight() > maxWaiting)) {
        if (Status s = writeChunk(*job); !s.isOk()) return s;
    }
    return Status::ok();
}

Status McapWriter::writeChunk(ChunkJob& job) {
    if (!job.status.isOk()) {
        lostMessages_ += job.messages;
        return job.status;
    }
    ChunkIndexRecord index;
    index.messageStartTime = job.startTime;
    index.messageEndTime = job.endTime;
    index.chunkStartOffset = offset_;
    index.chunkLength = job.chunkLength;
    for (const auto& [channelId, at] : job.indexOffsets) {
        index.messageIndexOffsets[channelId] = offset_ + at;
    }
    index.messageIndexLength = job.bytes.size() - job.chunkLength;
    index.compression = compressionName(options_.compression);
    index.compressedSize = job.compressedSize;
    index.uncompressedSize = job.uncompressedSize;
    // The chunk and its message indexes go out in one write, so a crash between them cannot
    // leave a chunk whose index is missing.
    if (auto s = writeBytes(job.bytes, job.bytesCrc); !s.isOk()) {
        lostMessages_ += job.messages;
        return s;
    }
    if (options_.sync == SyncPolicy::EveryChunk) {
        if (auto s = file_->syncSoon(); !s.isOk()) return s;
    }

    // The statistics count what is on disk, so a chunk lost to a full disk is not in them.
    if (statistics_.messageCount == 0) {
        statistics_.messageStartTime = job.startTime, statistics_.messageEndTime = job.endTime;
    }
    statistics_.messageStartTime = std::min(statistics_.messageStartTime, job.startTime);
    statistics_.messageEndTime = std::max(statistics_.messageEndTime, job.endTime);
    statistics_.messageCount += job.messages;
    for (const auto& [channelId, entries] : job.messageIndex) {
        statistics_.channelMessageCounts[channelId] += entries.size();
    }
    summaryRecordBytes_ += kRecordPrefixSize + chunkIndexContent(index).size();
    chunkIndexes_.push_back(std::move(index));
    ++statistics_.chunkCount;
    // The chunk is on disk and counted; a disk too full to keep room for the summary stops
    // the recording here, while the room set aside so far still holds the summary.
    return keepRoomForSummary();
}

Status McapWriter::close() {
    if (!file_) return Status::ok();
    // Every chunk is written that can be. One that cannot (disk full) is given up, so that
    // what is already on disk still gets its summary: the file stays valid and indexed.
    Status lastChunk = Status::ok();
    closing_ = true;
    if (open_->messages > 0) pipeline_->submit(std::move(open_));
    open_ = std::make_unique<ChunkJob>();
    while (auto job = pipeline_->takeOldest(true)) {
        if (Status s = writeChunk(*job); !s.isOk() && lastChunk.isOk()) lastChunk = s;
    }
    file_->releaseReserve();  // now the summary's room

    std::vector<uint8_t> dataEnd;
    ByteWriter(dataEnd).put<uint32_t>(crc_);
    const auto leftWithoutIndex = [&](const Status& s) {
        return Status(s.code(), s.message() + "; " + file_->path() +
                                    " is left without its index: livgm log recover makes it whole");
    };
    if (auto s = writeRecord(Opcode::DataEnd, dataEnd); !s.isOk()) {
        return finishFile(leftWithoutIndex(s));
    }

    // Summary: records grouped by opcode, each group located by a Summary Offset record.
    const uint64_t summaryStart = offset_;
    std::vector<uint8_t> summary;
    std::vector<std::tuple<Opcode, uint64_t, uint64_t>> groups;
    const auto group = [&](Opcode opcode, const auto& records, auto contentOf) {
        if (records.empty()) return;
        const uint64_t start = summaryStart + summary.size();
        for (const auto& r : records) appendRecord(summary, opcode, contentOf(r));
        groups.emplace_back(opcode, start, summaryStart + summary.size() - start);
    };
    statistics_.schemaCount = static_cast<uint16_t>(schemas_.size());
    statistics_.channelCount = static_cast<uint32_t>(channels_.size());
    group(Opcode::Schema, schemas_, schemaContent);
    group(Opcode::Channel, channels_, channelContent);
    group(Opcode::Statistics, std::vector<StatisticsRecord>{statistics_}, statisticsContent);
    group(Opcode::ChunkIndex, chunkIndexes_, chunkIndexContent);
    group(Opcode::MetadataIndex, metadataIndexes_, metadataIndexContent);

    const uint64_t summaryOffsetStart = summaryStart + summary.size();
    for (const auto& [opcode, start, length] : groups) {
        std::vector<uint8_t> so;
        ByteWriter w(so);
        w.put<uint8_t>(static_cast<uint8_t>(opcode));
        w.put<uint64_t>(start);
        w.put<uint64_t>(length);
        appendRecord(summary, Opcode::SummaryOffset, so);
    }

    // The summary CRC covers the summary, the summary offsets and the footer up to the CRC.
    std::vector<uint8_t> footer;
    ByteWriter f(footer);
    f.put<uint8_t>(static_cast<uint8_t>(Opcode::Footer));
    f.put<uint64_t>(kFooterContentSize);
    f.put<uint64_t>(summaryStart);
    f.put<uint64_t>(summaryOffsetStart);
    const uint32_t summaryCrc = crc32Update(crc32Update(0, summary), footer);
    f.put<uint32_t>(summaryCrc);
    footer.insert(footer.end(), std::begin(kMcapMagic), std::end(kMcapMagic));
    summary.insert(summary.end(), footer.begin(), footer.end());

    if (Status s = writeBytes(summary); !s.isOk()) return finishFile(leftWithoutIndex(s));
    return finishFile(lastChunk);
}

Status McapWriter::finishFile(Status status) {
    if (options_.sync != SyncPolicy::Never) {
        if (Status s = file_->sync(); !s.isOk() && status.isOk()) status = s;
    }
    if (Status s = file_->close(); !s.isOk() && status.isOk()) status = s;
    file_.reset();
    pipeline_.reset();
    return status;
}

}  // namespace livgm::recorder
