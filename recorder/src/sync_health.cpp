// SPDX-License-Identifier: MIT
#include "livgm/recorder/sync_health.hpp"

#include "livgm/recorder/ros2_encoding.hpp"
#include "ros2_schemas.hpp"

namespace livgm::recorder {
namespace {

std::string ptpText(const core::SyncStatus& s) {
    if (!s.ptpReachable) return "ptp4l not answering";
    return "ptp " + s.ptpPortState + (s.ptpMasterPresent ? "" : ", NO MASTER");
}

}  // namespace

void SyncHealthTracker::add(const std::string& schema, std::span<const uint8_t> cdr, int64_t stampNs) {
    if (schema == schemas::triggerEvent().name) {
        health_.present = true;
        if (const auto e = decodeTriggerEvent(cdr); e && e->edge == 1) ++health_.risingEdges[e->line];
    } else if (schema == schemas::syncStatus().name) {
        health_.present = true;
        const auto s = decodeSyncStatus(cdr);
        if (!s) return;
        if (s->ptpEnabled && (!health_.hasStatus || ptpText(*s) != ptpText(health_.last))) {
            health_.events.push_back({stampNs, ptpText(*s)});
        }
        if (!s->lastError.empty() && (!health_.hasStatus || s->lastError != health_.last.lastError)) {
            health_.events.push_back({stampNs, "SYNC: " + s->lastError});
        }
        if (health_.hasStatus && s->missedEdges > health_.last.missedEdges) {
            health_.events.push_back({stampNs, "SYNC: " + std::to_string(s->missedEdges - health_.last.missedEdges) +
                                                   " trigger edges missed (the generator woke too late)"});
        }
        health_.last = *s;
        health_.hasStatus = true;
    } else if (schema == schemas::frameInfo().name) {
        if (const auto f = decodeFrameInfo(cdr)) ++(f->triggerMatched ? health_.framesMatched : health_.framesUnmatched);
    }
}

}  // namespace livgm::recorder
