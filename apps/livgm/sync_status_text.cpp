// SPDX-License-Identifier: MIT
#include "sync_status_text.hpp"

#include <fmt/format.h>

#include "livgm/core/json_writer.hpp"

namespace livgm::apps {

std::string syncStatusLine(const core::SyncStatus& s) {
    std::string line = fmt::format("trigger {} edges, pps {}, gprmc {}, late {:.1f} us (max {:.1f}){}{}",
                                   s.triggerEdges, s.ppsEdges, s.nmeaSentences, s.lastLatenessNs / 1e3,
                                   s.maxLatenessNs / 1e3, s.missedEdges ? fmt::format(", {} missed", s.missedEdges) : "",
                                   s.realtimePriority ? "" : " (normal priority)");
    if (s.capturedEdges) line += fmt::format(", captured {}", s.capturedEdges);
    if (s.framesMatched + s.framesUnmatched) {
        line += fmt::format(", frames matched {} unmatched {}", s.framesMatched, s.framesUnmatched);
    }
    if (s.ptpEnabled) {
        line += s.ptpReachable ? fmt::format(", ptp {} {} ns (delay {} ns){}", s.ptpPortState, s.ptpOffsetNs,
                                             s.ptpPathDelayNs, s.ptpMasterPresent ? "" : " NO MASTER")
                               : ", ptp4l not answering";
    }
    for (const auto& c : s.clocks) {
        if (!c.valid) continue;
        line += fmt::format("; {} offset {:.6f} s drift {:+.2f} ppm", c.name, c.offsetNs / 1e9, c.driftPpm);
        if (c.uncertaintyNs >= 0) line += fmt::format(" +-{:.1f} us", c.uncertaintyNs / 1e3);
    }
    if (!s.lastError.empty()) line += "; " + s.lastError;
    return line;
}

std::string syncStatusJson(const core::SyncStatus& s) {
    core::JsonWriter j(/*oneLine=*/true);
    j.beginObject();
    j.field("stamp_ns", s.header.stamp.nanoseconds());
    j.field("realtime_priority", s.realtimePriority);
    j.field("trigger_edges", s.triggerEdges).field("pps_edges", s.ppsEdges).field("nmea_sentences", s.nmeaSentences);
    j.field("missed_edges", s.missedEdges).field("last_lateness_ns", s.lastLatenessNs);
    j.field("max_lateness_ns", s.maxLatenessNs).field("captured_edges", s.capturedEdges);
    j.field("frames_matched", s.framesMatched).field("frames_unmatched", s.framesUnmatched);
    j.key("ptp").beginObject();
    j.field("enabled", s.ptpEnabled).field("reachable", s.ptpReachable).field("port_state", s.ptpPortState);
    j.field("master_present", s.ptpMasterPresent).field("offset_ns", s.ptpOffsetNs);
    j.field("path_delay_ns", s.ptpPathDelayNs);
    j.endObject();
    j.key("clocks").beginArray();
    for (const auto& c : s.clocks) {
        j.beginObject();
        j.field("name", c.name).field("valid", c.valid).field("offset_ns", c.offsetNs);
        j.field("reference_device_ns", c.referenceDeviceNs).field("drift_ppm", c.driftPpm);
        j.field("uncertainty_ns", c.uncertaintyNs).field("pairs", c.pairs).field("outliers", c.outliers);
        j.field("resets", c.resets);
        j.endObject();
    }
    j.endArray();
    j.field("last_error", s.lastError);
    j.endObject();
    return j.str();
}

}  // namespace livgm::apps
