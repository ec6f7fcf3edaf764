// SPDX-License-Identifier: MIT
#include "log_summary_json.hpp"

#include "sync_status_text.hpp"

#include "livgm/core/json_writer.hpp"

namespace livgm::apps {

const char* anomalyKindName(recorder::TopicSummary::Anomaly::Kind kind) {
    using Kind = recorder::TopicSummary::Anomaly::Kind;
    return kind == Kind::Gap ? "gap" : kind == Kind::TimeBackwards ? "time_backwards" : "rate_drop";
}

std::string logSummaryJson(const recorder::LogSummary& s) {
    core::JsonWriter j;
    j.beginObject();
    j.field("path", s.path)
        .field("file_bytes", s.scan.fileSize)
        .field("health", toString(s.scan.health));
    j.field("detail", s.scan.detail)
        .field("profile", s.scan.profile)
        .field("library", s.scan.library);
    j.field("messages", s.scan.messageCount).field("chunks", s.scan.chunkCount);
    j.field("readable_bytes", s.scan.readableBytes)
        .field("has_summary", s.scan.statistics.has_value());
    j.field("summary_mismatch", s.statisticsMismatch);
    j.key("topics").beginArray();
    for (const auto& t : s.topics) {
        j.beginObject()
            .field("topic", t.topic)
            .field("type", t.schema)
            .field("messages", t.messages);
        j.field("rate_hz", t.rateHz())
            .field("first_stamp_ns", t.firstStampNs)
            .field("last_stamp_ns", t.lastStampNs);
        j.field("largest_gap_ns", t.largestGapNs)
            .field("largest_gap_at_ns", t.largestGapAtNs)
            .field("bytes", t.bytes)
            .field("usual_period_ns", t.usualPeriodNs);
        j.key("anomalies").beginArray();
        for (const auto& a : t.anomalies) {
            j.beginObject()
                .field("kind", anomalyKindName(a.kind))
                .field("start_ns", a.startNs)
                .field("end_ns", a.endNs);
            if (a.kind == recorder::TopicSummary::Anomaly::Kind::RateDrop)
                j.field("rate_hz", a.rateHz);
            j.endObject();
        }
        j.endArray().field("more_anomalies", t.moreAnomalies);
        j.endObject();
    }
    j.endArray();
    if (s.hasDropRecord) {
        j.key("drops").beginObject();
        for (const auto& [key, value] : s.drops) j.field(key, uint64_t{std::stoull(value)});
        j.endObject();
    }
    j.key("devices").beginArray();
    for (const auto& d : s.devices) {
        j.beginObject()
            .field("topic", d.topic)
            .field("device", d.device)
            .field("kind", d.kind)
            .field("reconnects", d.reconnects)
            .field("failed_frames", d.failedFrames)
            .field("underruns", d.underruns)
            .field("missing_frames", d.missingFrames)
            .field("completed_frames", d.completedFrames);
        j.field("lost_packets", d.lostPackets).field("malformed_datagrams", d.malformedDatagrams);
        j.field("stranger_datagrams", d.strangerDatagrams)
            .field("time_sync_source", int{d.timeSyncSource});
        j.key("events").beginArray();
        for (const auto& e : d.events)
            j.beginObject().field("stamp_ns", e.stampNs).field("what", e.what).endObject();
        j.endArray().endObject();
    }
    j.endArray();
    if (s.sync.present) {
        j.key("sync").beginObject();
        j.key("rising_edges").beginObject();
        for (const auto& [line, n] : s.sync.risingEdges) j.field(line, n);
        j.endObject();
        j.field("frames_matched", s.sync.framesMatched).field("frames_unmatched", s.sync.framesUnmatched);
        if (s.sync.hasStatus) j.key("last_status").raw(syncStatusJson(s.sync.last));
        j.key("events").beginArray();
        for (const auto& e : s.sync.events) j.beginObject().field("stamp_ns", e.stampNs).field("what", e.what).endObject();
        j.endArray().endObject();
    }
    j.endObject();
    return j.str();
}


}  // namespace livgm::apps
