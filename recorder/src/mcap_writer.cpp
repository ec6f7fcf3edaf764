// SPDX-License-Identifier: MIT
#include "livgm/recorder/mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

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

McapWriter::~McapWriter() {
    // A writer dropped without close() leaves what a crash would: a readable, truncated file.
    if (fd_ >= 0) ::close(fd_);
}

Status McapWriter::open(const std::string& path, const McapWriterOptions& options) {
    if (fd_ >= 0) return Status(StatusCode::Internal, "McapWriter::open called twice");
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ < 0) {
        return Status(StatusCode::IoError,
                      "cannot create " + path + ": " + std::strerror(errno) +
                          (errno == EEXIST ? " (it exists; pick another --out)" : ""));
    }
    path_ = path;
    options_ = options;
    if (auto s = writeBytes(kMcapMagic); !s.isOk()) return s;
    std::vector<uint8_t> header;
    ByteWriter w(header);
    w.string(options.profile);
    w.string(options.library);
    return writeRecord(Opcode::Header, header);
}

Status McapWriter::writeBytes(std::span<const uint8_t> bytes) {
    while (!bytes.empty()) {
        const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            return Status(StatusCode::IoError,
                          "writing " + path_ + " failed: " + std::strerror(errno));
        }
        crc_ = crc32Update(crc_, bytes.first(static_cast<size_t>(n)));
        offset_ += static_cast<uint64_t>(n);
        bytes = bytes.subspan(static_cast<size_t>(n));
    }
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
    if (fd_ < 0) return Status(StatusCode::Internal, "McapWriter::addSchema before open");
    SchemaRecord schema{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
    if (auto s = writeRecord(Opcode::Schema, schemaContent(schema)); !s.isOk()) return s;
    schemas_.push_back(schema);
    return schema.id;
}

Result<uint16_t> McapWriter::addChannel(const std::string& topic, uint16_t schemaId,
                                        const std::string& messageEncoding,
                                        const std::map<std::string, std::string>& metadata) {
    if (fd_ < 0) return Status(StatusCode::Internal, "McapWriter::addChannel before open");
    if (channels_.size() >= 65535)
        return Status(StatusCode::InvalidInput, "more than 65535 channels");
    ChannelRecord channel{static_cast<uint16_t>(channels_.size() + 1), schemaId, topic,
                          messageEncoding, metadata};
    if (auto s = writeRecord(Opcode::Channel, channelContent(channel)); !s.isOk()) return s;
    channels_.push_back(channel);
    statistics_.channelMessageCounts[channel.id] = 0;
    return channel.id;
}

Status McapWriter::write(uint16_t channelId, uint32_t sequence, uint64_t logTime,
                         uint64_t publishTime, std::span<const uint8_t> data) {
    if (fd_ < 0) return Status(StatusCode::Internal, "McapWriter::write on a closed writer");
    if (channelId == 0 || channelId > channels_.size()) {
        return Status(StatusCode::Internal,
                      "write to unknown channel " + std::to_string(channelId));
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

    if (statistics_.messageCount == 0) {
        statistics_.messageStartTime = logTime, statistics_.messageEndTime = logTime;
    }
    statistics_.messageStartTime = std::min(statistics_.messageStartTime, logTime);
    statistics_.messageEndTime = std::max(statistics_.messageEndTime, logTime);
    ++statistics_.messageCount;
    ++statistics_.channelMessageCounts[channelId];

    if (chunk_.size() >= options_.chunkSize) return flushChunk();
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

    chunkIndexes_.push_back(std::move(index));
    ++statistics_.chunkCount;
    chunk_.clear();
    chunkMessageIndex_.clear();
    return Status::ok();
}

Status McapWriter::close() {
    if (fd_ < 0) return Status::ok();
    if (auto s = flushChunk(); !s.isOk()) return s;

    std::vector<uint8_t> dataEnd;
    ByteWriter(dataEnd).put<uint32_t>(crc_);
    if (auto s = writeRecord(Opcode::DataEnd, dataEnd); !s.isOk()) return s;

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
    if (s.isOk() && ::fsync(fd_) != 0) {
        s = Status(StatusCode::IoError, "fsync of " + path_ + " failed: " + std::strerror(errno));
    }
    if (::close(fd_) != 0 && s.isOk()) {
        s = Status(StatusCode::IoError, "closing " + path_ + " failed: " + std::strerror(errno));
    }
    fd_ = -1;
    return s;
}

}  // namespace livgm::recorder
