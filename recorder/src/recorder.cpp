// SPDX-License-Identifier: MIT
#include "livgm/recorder/recorder.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>


namespace livgm::recorder {

using core::Result;
using core::Status;

Result<std::unique_ptr<Recorder>> Recorder::open(const RecorderOptions& options,
                                                 std::shared_ptr<core::MessageQueue> queue) {
    std::unique_ptr<Recorder> recorder(new Recorder(options, std::move(queue)));
    if (auto s = recorder->writer_.open(options.path, options.mcap); !s.isOk()) return s;
    return recorder;
}

Recorder::Recorder(RecorderOptions options, std::shared_ptr<core::MessageQueue> queue)
    : options_(std::move(options)), queue_(std::move(queue)) {}

Recorder::~Recorder() {
    if (thread_.joinable()) {
        queue_->close();
        thread_.join();
    }
}

void Recorder::start() {
    thread_ = std::thread([this] { run(); });
}

Status Recorder::writeOne(const core::Message& message) {
    if (auto s = writer_.write(message); !s.isOk()) return s;
    std::lock_guard lock(mutex_);
    ++counters_.messagesWritten;
    counters_.topics[message.topic] = writer_.topics().at(message.topic);
    counters_.fileBytes = writer_.bytesWritten();
    return Status::ok();
}

void Recorder::run() {
    pthread_setname_np(pthread_self(), "recorder");
    auto chunkOpened = std::chrono::steady_clock::now();
    bool failed = false;
    while (!queue_->closedAndEmpty()) {
        auto message = queue_->pop(std::chrono::milliseconds(100));
        if (message && !failed) {
            if (writer_.openChunkBytes() == 0) chunkOpened = std::chrono::steady_clock::now();
            if (Status s = writeOne(*message); !s.isOk()) {
                // Keep draining so drivers never back up, but say loudly that data is lost.
                spdlog::error("recorder: {}; recording into {} stops here", s.message(),
                              options_.path);
                std::lock_guard lock(mutex_);
                error_ = s;
                failed = true;
            }
        } else if (message) {
            std::lock_guard lock(mutex_);
            ++counters_.messagesLost;
        }
        if (!failed && writer_.openChunkBytes() > 0 &&
            std::chrono::steady_clock::now() - chunkOpened >= options_.maxChunkAge) {
            if (Status s = writer_.flushChunk(); !s.isOk()) {
                std::lock_guard lock(mutex_);
                error_ = s, failed = true;
            }
        }
    }
    Status closed = writer_.close();
    std::lock_guard lock(mutex_);
    counters_.fileBytes = writer_.bytesWritten();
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

}  // namespace livgm::recorder
