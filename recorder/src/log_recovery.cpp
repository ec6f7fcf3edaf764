// SPDX-License-Identifier: MIT
#include "livgm/recorder/log_recovery.hpp"

#include <map>

#include "livgm/recorder/mcap_writer.hpp"

namespace livgm::recorder {

core::Result<RecoveryReport> recoverLog(const std::string& input, const std::string& output,
                                        const RecoveryOptions& recovery) {
    RecoveryReport report;
    // First a read-only pass: an intact file is left alone, a foreign one refused.
    const ScanReport first = scanMcapFile(input, {});
    report.inputHealth = first.health;
    report.inputDetail = first.detail;
    if (first.health == FileHealth::NotMcap)
        return core::Status(core::StatusCode::InvalidInput, input + ": " + first.detail);
    if (first.health == FileHealth::Complete) return report;

    McapWriter writer;
    McapWriterOptions options;
    options.profile = first.profile.empty() ? "ros2" : first.profile;
    options.library = first.library.empty() ? "livgm log recover"
                                            : first.library + " (recovered by livgm log recover)";
    options.compressionThreads = recovery.compressionThreads;
    // The input stays on disk until the output is complete, so a crash during recovery loses
    // nothing: one fsync at the end is enough, not one per chunk as while recording.
    options.sync = SyncPolicy::OnClose;
    if (auto s = writer.open(output, options); !s.isOk()) return s;

    // Ids are re-issued in the order records appear; the messages keep their sequence numbers
    // and both times, so nothing a reader relies on changes.
    std::map<uint16_t, SchemaRecord> schemas;
    std::map<uint16_t, uint16_t> schemaIds, channelIds;
    core::Status failure;
    ScanCallbacks callbacks;
    callbacks.onSchema = [&](const SchemaRecord& s) { schemas[s.id] = s; };
    callbacks.onChannel = [&](const ChannelRecord& c) {
        if (!failure.isOk()) return;
        uint16_t schemaId = 0;
        if (c.schemaId != 0) {
            if (!schemaIds.count(c.schemaId)) {
                const auto& s = schemas[c.schemaId];
                auto id = writer.addSchema(s.name, s.encoding, s.data);
                if (!id.isOk()) return void(failure = id.status());
                schemaIds[c.schemaId] = id.value();
            }
            schemaId = schemaIds[c.schemaId];
        }
        auto id = writer.addChannel(c.topic, schemaId, c.messageEncoding, c.metadata);
        if (!id.isOk()) return void(failure = id.status());
        channelIds[c.id] = id.value();
    };
    callbacks.onMessage = [&](const MessageView& m) {
        if (!failure.isOk()) return;
        if (auto s =
                writer.write(channelIds[m.channelId], m.sequence, m.logTime, m.publishTime, m.data);
            !s.isOk()) {
            failure = s;
            return;
        }
        ++report.messages;
    };
    callbacks.onMetadata = [&](const MetadataRecord& m) {
        if (failure.isOk()) failure = writer.addMetadata(m);
    };
    const ScanReport second = scanMcapFile(input, callbacks);
    if (!failure.isOk()) return failure;
    if (auto s = writer.close(); !s.isOk()) return s;
    report.written = true;
    report.chunks = second.chunkCount;
    report.lostBytes = second.fileSize - second.readableBytes;
    return report;
}

}  // namespace livgm::recorder
