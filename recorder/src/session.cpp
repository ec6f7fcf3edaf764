// SPDX-License-Identifier: MIT
#include "livgm/recorder/session.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "livgm/core/json_writer.hpp"

namespace livgm::recorder {

using core::Result;
using core::Status;
using core::StatusCode;

namespace {

std::string utcText(core::Stamp stamp, const char* format) {
    const time_t seconds = static_cast<time_t>(stamp.nanoseconds() / 1'000'000'000);
    tm utc{};
    gmtime_r(&seconds, &utc);
    char text[64];
    std::strftime(text, sizeof(text), format, &utc);
    return text;
}

}  // namespace

std::string logFileName(int index) {
    char name[32];
    std::snprintf(name, sizeof(name), "log_%03d.mcap", index);
    return name;
}

Result<std::string> createSessionDir(const std::string& outDir, const std::string& rigName,
                                     const std::string& rigFile, core::Stamp start) {
    std::error_code ec;
    std::filesystem::create_directories(outDir, ec);
    if (ec) {
        return Status(StatusCode::IoError, "cannot create the output folder " + outDir + ": " +
                                               ec.message() + "; pick a writable --out");
    }
    const std::string base = outDir + "/" + utcText(start, "%Y%m%d-%H%M%S") + "-" + rigName;
    std::string dir = base;
    // Two sessions started in the same second get distinct folders; nothing is overwritten.
    for (int n = 2; ::mkdir(dir.c_str(), 0755) != 0; ++n) {
        if (errno != EEXIST || n > 99) {
            return Status(StatusCode::IoError,
                          "cannot create " + dir + ": " + std::strerror(errno));
        }
        dir = base + "-" + std::to_string(n);
    }
    std::filesystem::copy_file(rigFile, dir + "/rig.yaml", ec);
    if (ec) {
        return Status(StatusCode::IoError,
                      "cannot copy " + rigFile + " into " + dir + ": " + ec.message());
    }
    return dir;
}

Status writeSessionJson(const std::string& path, const SessionReport& r) {
    core::JsonWriter j;
    j.beginObject();
    j.field("software", "livgm " + r.softwareVersion);
    j.field("rig", r.rigName).field("rig_file", r.rigFile);
    j.key("start")
        .beginObject()
        .field("ns", r.start.nanoseconds())
        .field("utc", utcText(r.start, "%Y-%m-%dT%H:%M:%SZ"))
        .endObject();
    j.key("stop")
        .beginObject()
        .field("ns", r.stop.nanoseconds())
        .field("utc", utcText(r.stop, "%Y-%m-%dT%H:%M:%SZ"))
        .endObject();
    j.field("duration_s", core::toSeconds(r.stop - r.start));
    j.field("stop_reason", r.stopReason);
    j.field("health", r.health);
    j.key("logs").beginArray();
    for (const auto& f : r.logFiles) j.value(f);
    j.endArray();
    j.key("recorder")
        .beginObject()
        .field("messages_written", r.recorder.messagesWritten)
        .field("messages_lost", r.recorder.messagesLost)
        .field("queue_drops", r.busDrops)
        .field("file_bytes", r.recorder.fileBytes)
        .field("disk_free_bytes", r.recorder.freeBytes);
    // A topic's drops are summed over the consumers: for the log only the recorder's count,
    // but a live mapper that fell behind is worth knowing about too.
    std::map<std::string, uint64_t> recorderDrops;
    for (const auto& q : r.queues) {
        if (q.name == "recorder") recorderDrops = q.droppedByTopic;
    }
    j.key("topics").beginObject();
    for (const auto& [topic, t] : r.recorder.topics) {
        j.key(topic)
            .beginObject()
            .field("schema", t.schema)
            .field("messages", t.messages)
            .field("bytes", t.bytes)
            .field("dropped", recorderDrops.count(topic) ? recorderDrops.at(topic) : 0)
            .endObject();
    }
    // A topic whose every message was dropped still shows up.
    for (const auto& [topic, n] : recorderDrops) {
        if (r.recorder.topics.count(topic)) continue;
        j.key(topic).beginObject().field("messages", 0).field("dropped", n).endObject();
    }
    j.endObject().endObject();
    j.key("queues").beginArray();
    for (const auto& q : r.queues) {
        j.beginObject()
            .field("consumer", q.name)
            .field("delivered", q.delivered)
            .field("dropped", q.dropped)
            .field("peak_bytes", static_cast<uint64_t>(q.peakQueuedBytes))
            .field("max_bytes", static_cast<uint64_t>(q.maxQueuedBytes));
        j.key("dropped_by_topic").beginObject();
        for (const auto& [topic, n] : q.droppedByTopic) j.field(topic, n);
        j.endObject().endObject();
    }
    j.endArray();
    j.key("devices").beginArray();
    for (const auto& d : r.devices) {
        j.beginObject().field("name", d.name).field("state", d.state);
        if (!d.lastError.empty()) j.field("last_error", d.lastError);
        j.key("counters").beginObject();
        for (const auto& [k, v] : d.counters) j.field(k, v);
        j.endObject().endObject();
    }
    j.endArray();
    j.endObject();

    // Write beside, then rename: a crash leaves the old file or the new one, never half of one.
    const std::string temp = path + ".tmp";
    {
        std::ofstream out(temp, std::ios::trunc);
        out << j.str();
        if (!out.flush()) return Status(StatusCode::IoError, "cannot write " + temp);
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0) {
        return Status(StatusCode::IoError,
                      "cannot rename " + temp + " to " + path + ": " + std::strerror(errno));
    }
    return Status::ok();
}

}  // namespace livgm::recorder
