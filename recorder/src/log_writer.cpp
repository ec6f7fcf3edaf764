// SPDX-License-Identifier: MIT
#include "livgm/recorder/log_writer.hpp"

#include "livgm/recorder/ros2_encoding.hpp"

namespace livgm::recorder {

core::Status LogWriter::open(const std::string& path, const McapWriterOptions& options) {
    return writer_.open(path, options);
}

core::Result<uint16_t> LogWriter::channelFor(const core::Message& message) {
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
    topics_[message.topic].schema = schema.name;
    return id.value();
}

core::Status LogWriter::write(const core::Message& message) {
    auto channel = channelFor(message);
    if (!channel.isOk()) return channel.status();
    const auto payload = encodeCdr(message.payload);
    const auto& header = message.header();
    // MCAP times are unsigned; a stamp before 1970 (a device that never synced) is clamped.
    const auto toU64 = [](core::Stamp s) { return static_cast<uint64_t>(std::max<int64_t>(0, s.nanoseconds())); };
    if (auto s = writer_.write(channel.value(), sequences_[channel.value()]++, toU64(header.receiveTime),
                               toU64(header.stamp), payload);
        !s.isOk()) {
        return s;
    }
    auto& topic = topics_[message.topic];
    ++topic.messages;
    topic.bytes += payload.size();
    return core::Status::ok();
}

}  // namespace livgm::recorder
