// SPDX-License-Identifier: MIT
#include "livgm/recorder/recorder.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>
#include <sys/statvfs.h>

#include <cerrno>
#include <cstring>

#include "livgm/recorder/session.hpp"

namespace livgm::recorder {

using core::Result;
using core::Status;

namespace {

int64_t steadyNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

std::string megabytes(uint64_t bytes) { return std::to_string(bytes / 1'000'000) + " MB"; }

// How often the free space is looked at: statvfs is cheap, but not per message.
constexpr auto kSpaceCheckPeriod = std::chrono::milliseconds(200);

}  // namespace

Result<uint64_t> freeDiskBytes(const std::string& directory) {
    struct statvfs st {};
    if (::statvfs(directory.c_str(), &st) != 0) {
        return Status(core::StatusCode::IoError,
                      "cannot read the free space of " + directory + ": " + std::strerror(errno));
    }
    // f_bavail: what an unprivileged writer may still use (root's reserve excluded).
    return static_cast<uint64_t>(st.f_bavail) * st.f_frsize;
}

Result<std::unique_ptr<Recorder>> Recorder::open(const RecorderOptions& options,
                                                 std::shared_ptr<core::MessageQueue> queue) {
    std::unique_ptr<Recorder> recorder(new Recorder(options, std::move(queue)));
    if (!recorder->options_.openFile) recorder->options_.openFile = createPosixFile;
    const std::string name = logFileName(0);
    auto file = recorder->options_.openFile(options.directory + "/" + name);
    if (!file.isOk()) return file.status();
    if (auto s = recorder->writer_.open(std::move(file).value(), options.mcap, options.metadata);
        !s.isOk()) {
        return s;
    }
    recorder->counters_.files.push_back(name);
    if (auto s = recorder->checkFreeSpace(); !s.isOk()) return s;
    return recorder;
}

Recorder::Recorder(RecorderOptions options, std::shared_ptr<core::MessageQueue> queue)
    : options_(std::move(options)), queue_(std::move(queue)) {
    lastBeatNs_ = steadyNs();
}

Recorder::~Recorder() {
    if (thread_.joinable()) {
        queue_->close();
        thread_.join();
    }
}

void Recorder::start() {
    thread_ = std::thread([this] { run(); });
}

Status Recorder::checkFreeSpace() {
    lastSpaceCheck_ = std::chrono::steady_clock::now();
    auto free = freeDiskBytes(options_.directory);
    if (!free.isOk()) return free.status();
    {
        std::lock_guard lock(mutex_);
        counters_.freeBytes = free.value();
    }
    if (free.value() < options_.minFreeBytes) {
        return Status(core::StatusCode::IoError,
                      "free disk space is down to " + megabytes(free.value()) + ", below the " +
                          megabytes(options_.minFreeBytes) +
                          " minimum: recording stopped to keep the disk usable; free space or "
                          "record to another --out");
    }
    return Status::ok();
}

Status Recorder::splitIfDue(const core::Message& message) {
    const core::Stamp receive = message.header().receiveTime;
    const bool sizeDue = options_.maxFileBytes > 0 &&
                         writer_.bytesWritten() + writer_.bytesPending() >= options_.maxFileBytes;
    const bool timeDue = options_.maxFileDuration.count() > 0 && fileHasMessages_ &&
                         receive - fileFirstReceive_ >= options_.maxFileDuration;
    if (sizeDue || timeDue) {
        const std::string name = logFileName(++fileIndex_);
        auto file = options_.openFile(options_.directory + "/" + name);
        if (!file.isOk()) return file.status();
        if (auto s = writeDropRecord(); !s.isOk()) return s;
        if (auto s = writer_.continueIn(std::move(file).value()); !s.isOk()) return s;
        fileHasMessages_ = false;
        std::lock_guard lock(mutex_);
        counters_.files.push_back(name);
        spdlog::info("recorder: continuing in {}", name);
    }
    if (!fileHasMessages_) fileFirstReceive_ = receive, fileHasMessages_ = true;
    return Status::ok();
}

Status Recorder::writeDropRecord() {
    MetadataRecord drops{"drops", {}};
    for (const auto& [topic, counters] : writer_.topics()) drops.metadata[topic] = "0";
    if (options_.queueDrops) {
        for (const auto& [topic, n] : options_.queueDrops())
            drops.metadata[topic] = std::to_string(n);
    }
    {
        std::lock_guard lock(mutex_);
        drops.metadata["messages_lost"] = std::to_string(counters_.messagesLost);
    }
    return writer_.addMetadata(drops);
}

Status Recorder::closeFile() {
    // A disk too full for the record still gets its file closed: the record is a nicety.
    const Status dropRecord = writeDropRecord();
    const Status closed = writer_.close();
    return closed.isOk() ? dropRecord : closed;
}

Status Recorder::writeOne(const core::Message& message) {
    if (auto s = splitIfDue(message); !s.isOk()) return s;
    if (auto s = writer_.write(message); !s.isOk()) return s;
    publishCounters();
    return Status::ok();
}

void Recorder::publishCounters() {
    std::lock_guard lock(mutex_);
    counters_.messagesWritten = writer_.messagesWritten() - writer_.lostMessages();
    counters_.topics = writer_.topics();
    counters_.fileBytes = writer_.totalBytesWritten();
}

void Recorder::stopWriting(const std::string& reason, const Status& error) {
    spdlog::error("recorder: {}; recording into {} stops here", reason, options_.directory);
    writing_ = false;
    // Close now, not at the end: the file is made valid while the disk still has the room
    // that the given-up chunk freed.
    const Status closed = closeFile();
    if (!closed.isOk()) {
        spdlog::error("recorder: closing the file: {}; the {} messages of its open chunk are lost",
                      closed.message(), writer_.lostMessages());
    }
    publishCounters();
    std::lock_guard lock(mutex_);
    counters_.messagesLost += writer_.lostMessages();
    stopReason_ = reason;
    error_ = error;
}

void Recorder::run() {
    pthread_setname_np(pthread_self(), "recorder");
    auto chunkOpened = std::chrono::steady_clock::now();
    while (!queue_->closedAndEmpty()) {
        lastBeatNs_ = steadyNs();
        auto message = queue_->pop(std::chrono::milliseconds(100));
        if (!writing_) {
            // Keep draining so drivers never back up; every message is counted as lost.
            if (message) {
                std::lock_guard lock(mutex_);
                ++counters_.messagesLost;
            }
            continue;
        }
        Status s = Status::ok();
        if (message) {
            if (writer_.openChunkBytes() == 0) chunkOpened = std::chrono::steady_clock::now();
            s = writeOne(*message);
            if (!s.isOk()) {
                std::lock_guard lock(mutex_);
                ++counters_.messagesLost;  // it never reached a chunk
            }
        }
        const auto now = std::chrono::steady_clock::now();
        if (s.isOk() && writer_.openChunkBytes() > 0 && now - chunkOpened >= options_.maxChunkAge) {
            s = writer_.flushChunk();
        }
        if (s.isOk()) s = writer_.writeBuiltChunks();
        if (s.isOk() && now - lastSpaceCheck_ >= kSpaceCheckPeriod) s = checkFreeSpace();
        if (!s.isOk()) stopWriting(s.message(), s);
    }
    if (!writing_) return;
    const Status closed = closeFile();
    publishCounters();
    std::lock_guard lock(mutex_);
    counters_.messagesLost += writer_.lostMessages();
    if (error_.isOk()) error_ = closed;
}

Status Recorder::finish() {
    if (thread_.joinable()) thread_.join();
    std::lock_guard lock(mutex_);
    return error_;
}

RecorderCounters Recorder::counters() const {
    std::lock_guard lock(mutex_);
    return counters_;
}

std::string Recorder::stopReason() const {
    std::lock_guard lock(mutex_);
    return stopReason_;
}

core::Duration Recorder::stalledFor() const {
    return std::chrono::nanoseconds(steadyNs() - lastBeatNs_.load());
}

}  // namespace livgm::recorder
