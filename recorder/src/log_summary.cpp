// SPDX-License-Identifier: MIT
#include "livgm/recorder/log_summary.hpp"

#include <map>

#include "livgm/recorder/ros2_encoding.hpp"
#include "ros2_schemas.hpp"

namespace livgm::recorder {

double TopicSummary::rateHz() const {
    if (messages < 2 || lastStampNs <= firstStampNs) return 0;
    return static_cast<double>(messages - 1) * 1e9 /
           static_cast<double>(lastStampNs - firstStampNs);
}

namespace {

const char* syncName(uint8_t source) {
    static const char* kNames[] = {"none", "PTP", "GPS", "PPS", "abnormal (source lost)"};
    return source < 5 ? kNames[source] : "unknown";
}

// Appends what changed between two consecutive status messages of one device.
void noteChanges(DeviceHealth& d, const core::LidarStatus* before, const core::LidarStatus& now) {
    const int64_t t = now.header.stamp.nanoseconds();
    const auto changed = [&](auto field) { return !before || before->*field != now.*field; };
    if (changed(&core::LidarStatus::connected)) {
        const bool lost = before && now.reconnects > before->reconnects;
        d.events.push_back({t, now.connected ? "connected"
                               : lost        ? "CONNECTION LOST: no heartbeat reply"
                               : before      ? "disconnected: the driver stopped"
                                             : "waiting for the device"});
    }
    if (changed(&core::LidarStatus::workState) && now.workState == 4) {
        d.events.push_back({t, "ERROR state reported by the device"});
    } else if (before && before->workState == 4 && now.workState != 4) {
        d.events.push_back({t, "left the error state"});
    }
    if (changed(&core::LidarStatus::timeSyncSource)) {
        d.events.push_back(
            {t, std::string(now.timeSyncSource == 4 ? "TIME SYNC LOST: " : "time sync: ") +
                    syncName(now.timeSyncSource)});
    }
    if (changed(&core::LidarStatus::systemStatus) && now.systemStatus > 0) {
        d.events.push_back(
            {t, now.systemStatus == 2 ? "system status: error" : "system status: warning"});
    }
    if (before && now.lostPackets > before->lostPackets) {
        d.events.push_back(
            {t, std::to_string(now.lostPackets - before->lostPackets) + " packets lost"});
    }
    d.device = now.device;
    d.reconnects = now.reconnects;
    d.lostPackets = now.lostPackets;
    d.malformedDatagrams = now.malformedDatagrams;
    d.strangerDatagrams = now.strangerDatagrams;
    d.timeSyncSource = now.timeSyncSource;
}

// The same for a camera's status.
void noteChanges(DeviceHealth& d, const core::CameraStatus* before, const core::CameraStatus& now) {
    const int64_t t = now.header.stamp.nanoseconds();
    const uint64_t failed = core::failedBuffers(now);
    if (!before || before->connected != now.connected) {
        // The driver's error reads "lost: <why>" when the camera went away.
        const bool lost = now.lastError.rfind("lost: ", 0) == 0;
        d.events.push_back({t, now.connected                ? "connected"
                               : lost                       ? "CAMERA LOST: " + now.lastError.substr(6)
                               : before && before->connected ? "disconnected: the driver stopped"
                                                            : "waiting for the camera: " + now.lastError});
    }
    if (before && failed > d.failedFrames) {
        d.events.push_back({t, std::to_string(failed - d.failedFrames) + " frames failed (lost packets, timeouts, aborted)"});
    }
    if (before && now.malformed > before->malformed) {
        d.events.push_back({t, std::to_string(now.malformed - before->malformed) + " malformed frames: " + now.lastError});
    }
    d.device = now.device;
    d.reconnects = now.reconnects;
    if (before && now.underruns > before->underruns) {
        d.events.push_back({t, std::to_string(now.underruns - before->underruns) +
                                   " frames lost for want of a free buffer (the host fell behind)"});
    }
    d.failedFrames = failed;
    d.underruns = now.underruns;
    if (before && now.missingFrames > before->missingFrames) {
        d.events.push_back({t, std::to_string(now.missingFrames - before->missingFrames) +
                                   " frames never arrived (frame ids skipped)"});
    }
    d.missingFrames = now.missingFrames;
    d.completedFrames = now.completed;
    d.lostPackets = now.missingPackets;
    d.malformedDatagrams = now.malformed;
}

// The same for an IMU on a CAN bus.
void noteChanges(DeviceHealth& d, const core::ImuStatus* before, const core::ImuStatus& now) {
    const int64_t t = now.header.stamp.nanoseconds();
    if (!before || before->connected != now.connected) {
        const bool lost = before && now.lostLinks > before->lostLinks;
        d.events.push_back({t, now.connected                 ? "connected"
                               : lost                        ? "IMU LOST: " + now.lastError
                               : before && before->connected ? "disconnected: the driver stopped"
                               : now.lastError.empty()       ? "waiting for the IMU"
                                                             : "waiting for the IMU: " + now.lastError});
    }
    if (!before || before->busState != now.busState) {
        d.events.push_back({t, (now.busState == "bus-off" ? "BUS OFF" : "bus " + now.busState)});
    }
    if (before && now.restarts > before->restarts) {
        d.events.push_back({t, "CAN controller restarted " + std::to_string(now.restarts - before->restarts) + " times"});
    }
    if (before && now.incompleteSamples > before->incompleteSamples) {
        d.events.push_back({t, std::to_string(now.incompleteSamples - before->incompleteSamples) +
                                   " samples dropped incomplete (a frame missing or out of order)"});
    }
    if (before && now.flaggedSamples > before->flaggedSamples) {
        d.events.push_back({t, std::to_string(now.flaggedSamples - before->flaggedSamples) +
                                   " samples flagged by the sensor (status bits " +
                                   std::to_string(now.lastStatusBits) + ")"});
    }
    d.device = now.device;
    d.reconnects = now.lostLinks;
    d.lostPackets = now.incompleteSamples;
    d.malformedDatagrams = now.wrongLengthFrames + now.unknownFrames;
}

}  // namespace

LogSummary summarizeLog(const std::string& path) {
    LogSummary summary;
    summary.path = path;
    std::map<uint16_t, size_t> byChannel;
    std::map<uint16_t, std::string> schemaNames;
    std::map<uint16_t, uint64_t> counted;
    std::map<uint16_t, size_t> statusChannels;  // channel -> index in summary.devices
    std::map<uint16_t, core::LidarStatus> lastStatus;
    std::map<uint16_t, core::CameraStatus> lastCameraStatus;
    std::map<uint16_t, core::ImuStatus> lastImuStatus;
    std::map<uint16_t, std::vector<int64_t>> stamps;
    SyncHealthTracker sync;

    ScanCallbacks callbacks;
    callbacks.onSchema = [&](const SchemaRecord& s) { schemaNames[s.id] = s.name; };
    callbacks.onChannel = [&](const ChannelRecord& c) {
        byChannel[c.id] = summary.topics.size();
        TopicSummary topic;
        topic.topic = c.topic, topic.schema = schemaNames[c.schemaId];
        summary.topics.push_back(std::move(topic));
        const std::string& schema = schemaNames[c.schemaId];
        const char* kind = schema == schemas::cameraStatus().name ? "camera"
                           : schema == schemas::imuStatus().name  ? "imu"
                           : schema == schemas::lidarStatus().name ? "lidar"
                                                                   : nullptr;
        if (kind) {
            statusChannels[c.id] = summary.devices.size();
            DeviceHealth device;
            device.topic = c.topic;
            device.kind = kind;
            summary.devices.push_back(std::move(device));
        }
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
        stamps[m.channelId].push_back(stamp);
        sync.add(t.schema, m.data, stamp);
        const auto it = statusChannels.find(m.channelId);
        if (it == statusChannels.end()) return;
        DeviceHealth& device = summary.devices[it->second];
        // Each status against the one before it on the same channel.
        const auto follow = [&](auto& lastByChannel, auto decoded) {
            if (!decoded) return;
            const auto last = lastByChannel.find(m.channelId);
            noteChanges(device, last == lastByChannel.end() ? nullptr : &last->second, *decoded);
            lastByChannel[m.channelId] = *decoded;
        };
        if (device.kind == "camera") follow(lastCameraStatus, decodeCameraStatus(m.data));
        else if (device.kind == "imu") follow(lastImuStatus, decodeImuStatus(m.data));
        else follow(lastStatus, decodeLidarStatus(m.data));
    };
    callbacks.onMetadata = [&](const MetadataRecord& m) {
        if (m.name != "drops") return;
        summary.hasDropRecord = true;
        summary.drops = m.metadata;  // the last one wins: the totals when the file closed
    };
    summary.scan = scanMcapFile(path, callbacks);
    for (const auto& [channel, index] : byChannel) {
        // /sync/trigger interleaves the edges of several lines: not one periodic stream.
        if (summary.topics[index].schema == schemas::triggerEvent().name) continue;
        findAnomalies(stamps[channel], summary.topics[index]);
    }
    summary.sync = sync.health();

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
