// SPDX-License-Identifier: MIT
#include "livgm/recorder/mcap_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <set>
#include <vector>

#include "byte_io.hpp"
#include "compression.hpp"
#include "crc32.hpp"

namespace livgm::recorder {
namespace {

const char* opcodeName(uint8_t op) {
    static const char* kNames[] = {
        "invalid",          "Header",     "Footer",        "Schema",         "Channel",
        "Message",          "Chunk",      "Message Index", "Chunk Index",    "Attachment",
        "Attachment Index", "Statistics", "Metadata",      "Metadata Index", "Summary Offset",
        "Data End"};
    return op < sizeof(kNames) / sizeof(kNames[0]) ? kNames[op] : "unknown";
}

// Reads a file through a window of its bytes. Most records outside chunks are a few dozen
// bytes (schemas, channels, metadata, the summary), and a scan reads each as two pieces, its
// header and its body: one pread per piece made the system calls the scan's largest cost.
class FileReader {
  public:
    explicit FileReader(const std::string& path)
        : fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {}
    ~FileReader() {
        if (fd_ >= 0) ::close(fd_);
    }
    bool isOpen() const { return fd_ >= 0; }
    uint64_t size() const {
        struct stat st {};
        return fstat(fd_, &st) == 0 ? static_cast<uint64_t>(st.st_size) : 0;
    }
    bool read(uint64_t offset, uint64_t n, std::vector<uint8_t>& out) const {
        out.resize(n);
        if (n > kWindowBytes) return readFully(offset, n, out.data()) == n;
        if (offset < windowAt_ || offset + n > windowAt_ + windowBytes_) {
            if (!window_) window_ = std::make_unique_for_overwrite<uint8_t[]>(kWindowBytes);
            windowBytes_ = readFully(offset, kWindowBytes, window_.get());
            windowAt_ = offset;
            if (windowBytes_ < n) return false;
        }
        std::memcpy(out.data(), window_.get() + (offset - windowAt_), n);
        return true;
    }

  private:
    static constexpr uint64_t kWindowBytes = 64 * 1024;

    // Up to n bytes from offset: fewer only where the file ends or cannot be read.
    uint64_t readFully(uint64_t offset, uint64_t n, uint8_t* into) const {
        uint64_t done = 0;
        while (done < n) {
            const ssize_t r = ::pread(fd_, into + done, n - done, static_cast<off_t>(offset + done));
            if (r < 0 && errno == EINTR) continue;
            if (r <= 0) break;
            done += static_cast<uint64_t>(r);
        }
        return done;
    }

    int fd_;
    // The file's bytes from windowAt_ on; left uninitialised, as a scan of a small file reads
    // only a little of it.
    mutable std::unique_ptr<uint8_t[]> window_;
    mutable uint64_t windowAt_ = 0;
    mutable uint64_t windowBytes_ = 0;
};

// Walks the records of a file and of its chunks, feeding the callbacks once per schema and
// channel id however often they are repeated.
class Scanner {
  public:
    Scanner(const ScanCallbacks& callbacks, ScanReport& report) : cb_(callbacks), report_(report) {}

    // Returns false with the report filled in when the record is malformed.
    bool record(uint8_t opcode, std::span<const uint8_t> content, uint64_t at) {
        ByteReader r(content);
        switch (static_cast<Opcode>(opcode)) {
            case Opcode::Header:
                report_.profile = r.string();
                report_.library = r.string();
                break;
            case Opcode::Schema: {
                SchemaRecord s;
                s.id = r.get<uint16_t>();
                s.name = r.string();
                s.encoding = r.string();
                s.data = r.string();
                if (r.ok() && schemas_.insert(s.id).second && cb_.onSchema) cb_.onSchema(s);
                break;
            }
            case Opcode::Channel: {
                ChannelRecord c;
                c.id = r.get<uint16_t>();
                c.schemaId = r.get<uint16_t>();
                c.topic = r.string();
                c.messageEncoding = r.string();
                c.metadata = r.stringMap();
                if (r.ok() && channels_.insert(c.id).second && cb_.onChannel) cb_.onChannel(c);
                break;
            }
            case Opcode::Message: {
                MessageView m;
                m.channelId = r.get<uint16_t>();
                m.sequence = r.get<uint32_t>();
                m.logTime = r.get<uint64_t>();
                m.publishTime = r.get<uint64_t>();
                m.data = r.rest();
                if (!r.ok()) break;
                if (!channels_.count(m.channelId)) {
                    return corrupt(at, "a message refers to channel " +
                                           std::to_string(m.channelId) +
                                           ", which no Channel record defines");
                }
                ++report_.messageCount;
                if (cb_.onMessage) cb_.onMessage(m);
                break;
            }
            case Opcode::Chunk:
                return chunk(r, at);
            case Opcode::Metadata: {
                MetadataRecord m;
                m.name = r.string();
                m.metadata = r.stringMap();
                if (r.ok() && cb_.onMetadata) cb_.onMetadata(m);
                break;
            }
            default:
                break;  // indexes and attachments: not needed for a linear read
        }
        if (!r.ok()) {
            return corrupt(at,
                           std::string(opcodeName(opcode)) + " record is shorter than its fields");
        }
        return true;
    }

    bool corrupt(uint64_t at, const std::string& what) {
        report_.health = FileHealth::Corrupt;
        report_.detail = "byte " + std::to_string(at) + ": " + what;
        return false;
    }

  private:
    bool chunk(ByteReader& r, uint64_t at) {
        r.get<uint64_t>();  // message start and end time: the messages carry their own
        r.get<uint64_t>();
        const auto uncompressedSize = r.get<uint64_t>();
        const auto crc = r.get<uint32_t>();
        const std::string compression = r.string();
        const auto records = r.bytes(r.get<uint64_t>());
        if (!r.ok()) return corrupt(at, "Chunk record is shorter than its fields");
        auto data = decompress(compression, records, uncompressedSize);
        if (!data.isOk())
            return corrupt(
                at, "chunk " + std::to_string(report_.chunkCount) + ": " + data.status().message());
        if (crc != 0 && crc32Update(0, data.value()) != crc) {
            return corrupt(at, "chunk " + std::to_string(report_.chunkCount) +
                                   " fails its CRC: the file was damaged after it was written");
        }
        ByteReader inner(data.value());
        while (inner.remaining() > 0) {
            const auto op = inner.get<uint8_t>();
            const auto length = inner.get<uint64_t>();
            const auto content = inner.bytes(length);
            if (!inner.ok())
                return corrupt(at, "a record inside chunk " + std::to_string(report_.chunkCount) +
                                       " overruns the chunk");
            if (!record(op, content, at)) return false;
        }
        ++report_.chunkCount;
        return true;
    }

    const ScanCallbacks& cb_;
    ScanReport& report_;
    std::set<uint16_t> schemas_;
    std::set<uint16_t> channels_;
};

void truncated(ScanReport& report, const std::string& what) {
    report.health = FileHealth::Truncated;
    report.detail = what;
}

// Reads the summary section and checks it against the footer's CRC.
void readSummary(const FileReader& file, ScanReport& report) {
    const uint64_t size = report.fileSize;
    const uint64_t footerAt = size - sizeof(kMcapMagic) - kRecordPrefixSize - kFooterContentSize;
    std::vector<uint8_t> tail;
    if (size < report.readableBytes + kRecordPrefixSize + kFooterContentSize + sizeof(kMcapMagic) ||
        !file.read(footerAt, size - footerAt, tail) ||
        std::memcmp(tail.data() + tail.size() - sizeof(kMcapMagic), kMcapMagic,
                    sizeof(kMcapMagic)) != 0 ||
        tail[0] != static_cast<uint8_t>(Opcode::Footer)) {
        truncated(report,
                  "all data is readable, but the summary and footer are missing: the "
                  "recorder stopped while closing the file");
        return;
    }
    ByteReader footer(std::span<const uint8_t>(tail).subspan(kRecordPrefixSize));
    const auto summaryStart = footer.get<uint64_t>();
    footer.get<uint64_t>();
    const auto summaryCrc = footer.get<uint32_t>();
    if (summaryStart == 0) return;  // a file may have no summary
    if (summaryStart < report.readableBytes || summaryStart > footerAt) {
        report.health = FileHealth::Corrupt;
        report.detail = "the footer points to a summary at byte " + std::to_string(summaryStart) +
                        ", outside the file's summary area";
        return;
    }
    std::vector<uint8_t> summary;
    file.read(summaryStart, size - sizeof(kMcapMagic) - 4 - summaryStart, summary);
    if (summaryCrc != 0 && crc32Update(0, summary) != summaryCrc) {
        report.health = FileHealth::Corrupt;
        report.detail = "the summary section fails its CRC";
        return;
    }
    ByteReader r(std::span<const uint8_t>(summary).first(footerAt - summaryStart));
    while (r.remaining() > 0 && r.ok()) {
        const auto op = r.get<uint8_t>();
        ByteReader content(r.bytes(r.get<uint64_t>()));
        if (op == static_cast<uint8_t>(Opcode::Statistics)) {
            StatisticsRecord s;
            s.messageCount = content.get<uint64_t>();
            s.schemaCount = content.get<uint16_t>();
            s.channelCount = content.get<uint32_t>();
            s.attachmentCount = content.get<uint32_t>();
            s.metadataCount = content.get<uint32_t>();
            s.chunkCount = content.get<uint32_t>();
            s.messageStartTime = content.get<uint64_t>();
            s.messageEndTime = content.get<uint64_t>();
            s.channelMessageCounts = content.u64Map<uint16_t>();
            if (content.ok()) report.statistics = s;
        } else if (op == static_cast<uint8_t>(Opcode::ChunkIndex)) {
            ++report.chunkIndexCount;
        }
    }
    if (!r.ok()) {
        report.health = FileHealth::Corrupt;
        report.detail = "the summary section has a record that overruns it";
    }
}

}  // namespace

const char* toString(FileHealth health) {
    switch (health) {
        case FileHealth::Complete:
            return "complete";
        case FileHealth::Truncated:
            return "truncated";
        case FileHealth::Corrupt:
            return "corrupt";
        case FileHealth::NotMcap:
            return "not-mcap";
    }
    return "unknown";
}

ScanReport scanMcapFile(const std::string& path, const ScanCallbacks& callbacks) {
    ScanReport report;
    FileReader file(path);
    if (!file.isOpen()) {
        report.health = FileHealth::NotMcap;
        report.detail = "cannot open " + path + ": " + std::strerror(errno);
        return report;
    }
    report.fileSize = file.size();
    const uint64_t size = report.fileSize;
    std::vector<uint8_t> buffer;
    if (size == 0) {
        report.health = FileHealth::NotMcap;
        report.detail = "the file is empty (0 bytes): nothing was ever recorded into it";
        return report;
    }
    file.read(0, std::min<uint64_t>(size, sizeof(kMcapMagic)), buffer);
    if (std::memcmp(buffer.data(), kMcapMagic, buffer.size()) != 0) {
        report.health = FileHealth::NotMcap;
        report.detail = "not an MCAP file: it does not start with the MCAP magic bytes";
        return report;
    }
    if (size < sizeof(kMcapMagic)) {
        truncated(report, "the file ends inside the MCAP magic bytes");
        return report;
    }

    Scanner scanner(callbacks, report);
    uint32_t crc = crc32Update(0, buffer);
    uint64_t at = sizeof(kMcapMagic);
    report.readableBytes = at;
    bool sawHeader = false;
    std::vector<uint8_t> prefix;
    while (true) {
        if (callbacks.stopRequested && callbacks.stopRequested()) {
            report.detail = "the reader stopped at byte " + std::to_string(at);
            return report;
        }
        if (at == size) {
            truncated(report, "the file ends after " + std::to_string(size) +
                                  " bytes without a Data End record or footer: the recorder "
                                  "stopped without closing it (crash, kill or power cut)");
            return report;
        }
        if (size - at < kRecordPrefixSize) {
            truncated(report, "the file ends inside a record header at byte " + std::to_string(at));
            return report;
        }
        file.read(at, kRecordPrefixSize, prefix);
        ByteReader p(prefix);
        const auto opcode = p.get<uint8_t>();
        const auto length = p.get<uint64_t>();
        if (opcode == 0 || (!sawHeader && opcode != static_cast<uint8_t>(Opcode::Header))) {
            scanner.corrupt(at, "expected a record, found opcode " + std::to_string(opcode));
            return report;
        }
        sawHeader = true;
        if (length > size - at - kRecordPrefixSize) {
            truncated(report, "the file ends inside a " + std::string(opcodeName(opcode)) +
                                  " record that starts at byte " + std::to_string(at) + " (" +
                                  std::to_string(size - at - kRecordPrefixSize) + " of its " +
                                  std::to_string(length) + " bytes are there)");
            return report;
        }
        if (opcode == static_cast<uint8_t>(Opcode::DataEnd)) {
            file.read(at + kRecordPrefixSize, length, buffer);
            ByteReader d(buffer);
            const auto dataCrc = d.get<uint32_t>();
            if (dataCrc != 0 && dataCrc != crc) {
                scanner.corrupt(at, "the data section fails its CRC");
                return report;
            }
            report.readableBytes = at + kRecordPrefixSize + length;
            break;
        }
        if (opcode == static_cast<uint8_t>(Opcode::Footer)) {
            report.readableBytes = at;
            break;  // a file without Data End: go straight to the footer checks
        }
        file.read(at + kRecordPrefixSize, length, buffer);
        crc = crc32Update(crc32Update(crc, prefix), buffer);
        if (!scanner.record(opcode, buffer, at)) return report;
        at += kRecordPrefixSize + length;
        report.readableBytes = at;
    }
    readSummary(file, report);
    return report;
}

}  // namespace livgm::recorder
