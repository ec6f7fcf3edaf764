// SPDX-License-Identifier: MIT
#include "livgm/recorder/log_summary.hpp"

#include <map>

namespace livgm::recorder {

double TopicSummary::rateHz() const {
    if (messages < 2 || lastStampNs <= firstStampNs) return 0;
    return static_cast<double>(messages - 1) * 1e9 /
           static_cast<double>(lastStampNs - firstStampNs);
}

LogSummary summarizeLog(const std::string& path) {
    LogSummary summary;
    summary.path = path;
    std::map<uint16_t, size_t> byChannel;
    std::map<uint16_t, std::string> schemaNames;
    std::map<uint16_t, uint64_t> counted;

    ScanCallbacks callbacks;
    callbacks.onSchema = [&](const SchemaRecord& s) { schemaNames[s.id] = s.name; };
    callbacks.onChannel = [&](const ChannelRecord& c) {
        byChannel[c.id] = summary.topics.size();
        summary.topics.push_back({.topic = c.topic, .schema = schemaNames[c.schemaId]});
    };
    callbacks.onMessage = [&](const MessageView& m) {
        ++counted[m.channelId];
        TopicSummary& t = summary.topics[byChannel[m.channelId]];
        const auto stamp = static_cast<int64_t>(m.publishTime);
        if (t.messages == 0) {
            t.firstStampNs = t.lastStampNs = stamp;
        } else {
            const int64_t gap = stamp - t.lastStampNs;
            if (gap > t.largestGapNs) t.largestGapNs = gap, t.largestGapAtNs = stamp;
            t.firstStampNs = std::min(t.firstStampNs, stamp);
            t.lastStampNs = std::max(t.lastStampNs, stamp);
        }
        ++t.messages;
        t.bytes += m.data.size();
    };
    summary.scan = scanMcapFile(path, callbacks);

    if (summary.scan.statistics) {
        const auto& stats = *summary.scan.statistics;
        if (stats.messageCount != summary.scan.messageCount) {
            summary.statisticsMismatch =
                "the summary counts " + std::to_string(stats.messageCount) +
                " messages, the file holds " + std::to_string(summary.scan.messageCount);
        }
        for (const auto& [channel, count] : stats.channelMessageCounts) {
            if (counted[channel] != count && summary.statisticsMismatch.empty()) {
                summary.statisticsMismatch = "channel " + std::to_string(channel) +
                                             ": the summary counts " + std::to_string(count) +
                                             " messages, the file holds " +
                                             std::to_string(counted[channel]);
            }
        }
    }
    return summary;
}

}  // namespace livgm::recorder
