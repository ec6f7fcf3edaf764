// SPDX-License-Identifier: MIT
#include "livgm/recorder/recorder.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include "livgm/recorder/ros2_encoding.hpp"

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

Result<uint16_t> Recorder::channelFor(const core::Message& message) {
    if (auto it = channels_.find(message.topic); it != channels_.end()) return it->second;
    const Ros2Schema& schema = ros2SchemaOf(message.payload);
    auto schemaId = schemas_.find(schema.name);
    if (schemaId == schemas_.end()) {
        auto id = writer_.addSchema(schema.name, "ros2msg", schema.text);
        if (!id.isOk()) return id.status();
        schemaId = schemas_.emplace(schema.name, id.value()).first;
    }
    auto id = writer_.addChannel(message.topic, schemaId->second, "cdr",
                                 {{"offered_qos_profiles", ros2SensorQosYaml()}});
    if (!id.isOk()) return id.status();
    channels_[message.topic] = id.value();
    std::lock_guard lock(mutex_);
    counters_.topics[message.topic].schema = schema.name;
    return id.value();
}

Status Recorder::writeOne(const core::Message& message) {
    auto channel = channelFor(message);
    if (!channel.isOk()) return channel.status();
    const auto payload = encodeCdr(message.payload);
    const auto& header = message.header();
    const auto toU64 = [](core::Stamp s) {
        return static_cast<uint64_t>(std::max<int64_t>(0, s.nanoseconds()));
    };
    if (auto s = writer_.write(channel.value(), sequences_[channel.value()]++,
                               toU64(header.receiveTime), toU64(header.stamp), payload);
        !s.isOk()) {
        return s;
    }
    std::lock_guard lock(mutex_);
    ++counters_.messagesWritten;
    auto& topic = counters_.topics[message.topic];
    ++topic.messages;
    topic.bytes += payload.size();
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
