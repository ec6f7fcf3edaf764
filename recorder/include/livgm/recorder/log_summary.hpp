// SPDX-License-Identifier: MIT
// LogSummary: what `livgm log info` reports about one MCAP log, computed by reading it all.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "livgm/recorder/mcap_reader.hpp"
#include "livgm/recorder/sync_health.hpp"

namespace livgm::recorder {

struct TopicSummary {
    std::string topic;
    std::string schema;
    uint64_t messages = 0;
    uint64_t bytes = 0;        // CDR payload bytes
    int64_t firstStampNs = 0;  // measurement times (MCAP publishTime)
    int64_t lastStampNs = 0;
    int64_t largestGapNs = 0;    // between consecutive stamps
    int64_t largestGapAtNs = 0;  // the stamp that ends that gap
    double rateHz() const;

    // Where the stream was not what it usually is: gaps well past the usual period, stamps
    // that go backwards, and stretches where the rate fell below half of the usual.
    struct Anomaly {
        enum class Kind { Gap, TimeBackwards, RateDrop } kind;
        int64_t startNs = 0;
        int64_t endNs = 0;
        double rateHz = 0;  // RateDrop: the rate over the stretch
    };
    int64_t usualPeriodNs = 0;       // the median period between consecutive stamps
    std::vector<Anomaly> anomalies;  // in time order, at most kMaxAnomalies
    uint64_t moreAnomalies = 0;      // left out past that
};

// What the status topic of a device said over the log: its last counters and the moments its
// health changed (connection, error state, time-sync source).
struct DeviceHealth {
    std::string topic;
    std::string device;
    std::string kind = "lidar";  // lidar | camera | imu: a LidarStatus, CameraStatus or ImuStatus topic
    uint64_t failedFrames = 0;  // cameras: buffers the stream failed (lost packets, timeouts)
    uint64_t underruns = 0;     // cameras: frames lost for want of a free buffer
    uint64_t missingFrames = 0;  // cameras: frame ids that never arrived
    uint64_t completedFrames = 0;  // cameras: buffers the stream completed
    uint64_t reconnects = 0;      // IMUs: the times it was lost (silence, unplug, bus-off)
    uint64_t lostPackets = 0;     // IMUs: samples dropped incomplete
    uint64_t malformedDatagrams = 0;
    uint64_t strangerDatagrams = 0;
    uint8_t timeSyncSource = 0;
    using Event = LogEvent;
    std::vector<Event> events;
};

struct LogSummary {
    std::string path;
    ScanReport scan;
    std::vector<TopicSummary> topics;   // in channel order
    std::vector<DeviceHealth> devices;  // one per status topic
    SyncHealth sync;
    // Set when the file's Statistics disagree with what was read (a writer bug or damage).
    std::string statisticsMismatch;
    // What the recorder dropped before writing (queue full, disk too slow), from the "drops"
    // Metadata record it writes when it closes a file: totals for the session so far.
    bool hasDropRecord = false;
    std::map<std::string, std::string> drops;
};

inline constexpr size_t kMaxAnomalies = 20;

// Finds the anomalies of one topic from its stamps in file order (needs about 10 or more).
void findAnomalies(const std::vector<int64_t>& stamps, TopicSummary& topic);

LogSummary summarizeLog(const std::string& path);

}  // namespace livgm::recorder
