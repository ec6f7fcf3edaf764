// SPDX-License-Identifier: MIT
#include "livgm/recorder/mcap_writer.hpp"

#include "byte_io.hpp"
#include "compression.hpp"
#include "crc32.hpp"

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
    if (auto s = writeBytes(kMcapMagic); !s.isOk()) return s;
    std::vector<uint8_t> header;
    ByteWriter w(header);
    w.string(options.profile);
    w.string(options.library);
    return writeRecord(Opcode::Header, header);
}

// All or nothing: a write that fails part-way (disk full) is cut back off the file, so the file
// still ends on a record boundary and close() can finish it with what was written before.
Status McapWriter::writeBytes(std::span<const uint8_t> bytes) {
    if (Status s = file_->write(bytes); !s.isOk()) {
        (void)file_->truncate(offset_);
        return s;
    }
    crc_ = crc32Update(crc_, bytes);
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
    if (auto s = writeRecord(Opcode::Schema, schemaContent(schema)); !s.isOk()) return s;
    schemas_.push_back(schema);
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
    if (auto s = writeRecord(Opcode::Channel, channelContent(channel)); !s.isOk()) return s;
    channels_.push_back(channel);
    statistics_.channelMessageCounts[channel.id] = 0;
    return channel.id;
}

Status McapWriter::addMetadata(const MetadataRecord& metadata) {
    if (!file_) return Status(StatusCode::Internal, "McapWriter::addMetadata before open");
    const uint64_t at = offset_;
    if (auto s = writeRecord(Opcode::Metadata, metadataContent(metadata)); !s.isOk()) return s;
    metadataIndexes_.push_back({at, offset_ - at, metadata.name});
    ++statistics_.metadataCount;
    return Status::ok();
}

Status McapWriter::write(uint16_t channelId, uint32_t sequence, uint64_t logTime,
                         uint64_t publishTime, std::span<const uint8_t> data) {
    if (!file_) return Status(StatusCode::Internal, "McapWriter::write on a closed writer");
    if (channelId == 0 || channelId > channels_.size()) {
        return Status(StatusCode::Internal,
                      "write to unknown channel " + std::to_string(channelId));
    }
    // A full chunk goes out before the message joins a new one: write() either accepts the
    // message or leaves everything as it was.
    if (chunk_.size() >= options_.chunkSize) {
        if (auto s = flushChunk(); !s.isOk()) return s;
    }
    if (chunkMessageIndex_.empty()) chunkStart_ = logTime, chunkEnd_ = logTime;
    chunkStart_ = std::min(chunkStart_, logTime);
    chunkEnd_ = std::max(chunkEnd_, logTime);
    chunkMessageIndex_[channelId].emplace_back(logTime, chunk_.size());

    ByteWriter w(chunk_);
    w.put<uint8_t>(static_cast<uint8_t>(Opcode::Message));
    w.put<uint64_t>(2 + 4 + 8 + 8 + data.size());
    w.put<uint16_t>(channelId);
    w.put<uint32_t>(sequence);
    w.put<uint64_t>(logTime);
    w.put<uint64_t>(publishTime);
    w.bytes(data);

    ++chunkMessages_;
    return Status::ok();
}

Status McapWriter::flushChunk() {
    if (chunkMessageIndex_.empty()) return Status::ok();
    auto compressed = compress(options_.compression, chunk_, options_.zstdLevel);
    if (!compressed.isOk()) return compressed.status();

    ChunkIndexRecord index;
    index.messageStartTime = chunkStart_;
    index.messageEndTime = chunkEnd_;
    index.chunkStartOffset = offset_;
    index.compression = compressionName(options_.compression);
    index.compressedSize = compressed->size();
    index.uncompressedSize = chunk_.size();

    std::vector<uint8_t> content;
    ByteWriter w(content);
    w.put<uint64_t>(chunkStart_);
    w.put<uint64_t>(chunkEnd_);
    w.put<uint64_t>(chunk_.size());
    w.put<uint32_t>(crc32Update(0, chunk_));
    w.string(index.compression);
    w.put<uint64_t>(compressed->size());
    w.bytes(*compressed);

    // The chunk and its message indexes go out in one write, so a crash between them cannot
    // leave a chunk whose index is missing.
    std::vector<uint8_t> out;
    appendRecord(out, Opcode::Chunk, content);
    index.chunkLength = out.size();
    for (const auto& [channelId, entries] : chunkMessageIndex_) {
        index.messageIndexOffsets[channelId] = offset_ + out.size();
        std::vector<uint8_t> mi;
        ByteWriter m(mi);
        m.put<uint16_t>(channelId);
        m.put<uint32_t>(static_cast<uint32_t>(entries.size() * 16));
        for (const auto& [time, at] : entries) m.put<uint64_t>(time), m.put<uint64_t>(at);
        appendRecord(out, Opcode::MessageIndex, mi);
    }
    index.messageIndexLength = out.size() - index.chunkLength;
    if (auto s = writeBytes(out); !s.isOk()) return s;
    if (options_.sync == SyncPolicy::EveryChunk) {
        if (auto s = file_->syncSoon(); !s.isOk()) return s;
    }

    // The statistics count what is on disk, so a chunk lost to a full disk is not in them.
    if (statistics_.messageCount == 0) {
        statistics_.messageStartTime = chunkStart_, statistics_.messageEndTime = chunkEnd_;
    }
    statistics_.messageStartTime = std::min(statistics_.messageStartTime, chunkStart_);
    statistics_.messageEndTime = std::max(statistics_.messageEndTime, chunkEnd_);
    statistics_.messageCount += chunkMessages_;
    for (const auto& [channelId, entries] : chunkMessageIndex_) {
        statistics_.channelMessageCounts[channelId] += entries.size();
    }
    chunkIndexes_.push_back(std::move(index));
    ++statistics_.chunkCount;
    chunk_.clear();
    chunkMessageIndex_.clear();
    chunkMessages_ = 0;
    return Status::ok();
}

Status McapWriter::close() {
    if (!file_) return Status::ok();
    // A chunk that cannot be written (disk full) is given up so that what is already on disk
    // still gets its summary: the file stays valid and indexed.
    Status lastChunk = flushChunk();
    lostMessages_ += chunkMessages_;
    chunk_.clear();
    chunkMessageIndex_.clear();
    chunkMessages_ = 0;

    std::vector<uint8_t> dataEnd;
    ByteWriter(dataEnd).put<uint32_t>(crc_);
    if (auto s = writeRecord(Opcode::DataEnd, dataEnd); !s.isOk()) return finishFile(s);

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

    Status s = writeBytes(summary);
    return finishFile(lastChunk.isOk() ? s : lastChunk);
}

Status McapWriter::finishFile(Status status) {
    if (options_.sync != SyncPolicy::Never) {
        if (Status s = file_->sync(); !s.isOk() && status.isOk()) status = s;
    }
    if (Status s = file_->close(); !s.isOk() && status.isOk()) status = s;
    file_.reset();
    return status;
}

}  // namespace livgm::recorder
