// SPDX-License-Identifier: MIT
#include "livgm/recorder/log_writer.hpp"

#include "livgm/recorder/ros2_encoding.hpp"

namespace livgm::recorder {

core::Status LogWriter::open(const std::string& path, const McapWriterOptions& options,
                             std::vector<MetadataRecord> metadata) {
    auto file = createPosixFile(path);
    if (!file.isOk()) return file.status();
    return open(std::move(file).value(), options, std::move(metadata));
}

core::Status LogWriter::open(std::unique_ptr<OutputFile> file, const McapWriterOptions& options,
                             std::vector<MetadataRecord> metadata) {
    options_ = options;
    metadata_ = std::move(metadata);
    return startFile(std::move(file));
}

core::Status LogWriter::continueIn(std::unique_ptr<OutputFile> file) {
    if (auto s = writer_->close(); !s.isOk()) return s;
    lostBefore_ += writer_->lostMessages();
    bytesBefore_ += writer_->bytesWritten();
    writer_ = std::make_unique<McapWriter>();
    channels_.clear();
    schemas_.clear();
    return startFile(std::move(file));
}

core::Status LogWriter::startFile(std::unique_ptr<OutputFile> file) {
    if (auto s = writer_->open(std::move(file), options_); !s.isOk()) return s;
    for (const auto& m : metadata_) {
        if (auto s = writer_->addMetadata(m); !s.isOk()) return s;
    }
    return core::Status::ok();
}

core::Result<uint16_t> LogWriter::channelFor(const core::Message& message) {
    if (auto it = channels_.find(message.topic); it != channels_.end()) return it->second;
    const Ros2Schema& schema = ros2SchemaOf(message.payload);
    auto schemaId = schemas_.find(schema.name);
    if (schemaId == schemas_.end()) {
        auto id = writer_->addSchema(schema.name, "ros2msg", schema.text);
        if (!id.isOk()) return id.status();
        schemaId = schemas_.emplace(schema.name, id.value()).first;
    }
    auto id = writer_->addChannel(message.topic, schemaId->second, "cdr",
                                  {{"offered_qos_profiles", ros2SensorQosYaml()}});
    if (!id.isOk()) return id.status();
    channels_[message.topic] = id.value();
    topics_[message.topic].schema = schema.name;
    return id.value();
}

core::Status LogWriter::write(const core::Message& message) {
    auto channel = channelFor(message);
    if (!channel.isOk()) return channel.status();
    const auto cdr = encodeCdrPieces(message.payload);
    const auto& header = message.header();
    // MCAP times are unsigned; a stamp before 1970 (a device that never synced) is clamped.
    const auto toU64 = [](core::Stamp s) {
        return static_cast<uint64_t>(std::max<int64_t>(0, s.nanoseconds()));
    };
    uint32_t& sequence = sequences_[message.topic];
    if (auto s = writer_->write(channel.value(), sequence, toU64(header.receiveTime),
                                toU64(header.stamp), cdr.head, cdr.tail);
        !s.isOk()) {
        return s;
    }
    ++sequence;
    ++messagesWritten_;
    auto& topic = topics_[message.topic];
    ++topic.messages;
    topic.bytes += cdr.head.size() + cdr.tail.size();
    return core::Status::ok();
}

}  // namespace livgm::recorder
