// SPDX-License-Identifier: MIT
// The messages that cross module lines (DESIGN.md §3, §5). Plain data in SI units; drivers
// convert device units before publishing, and nobody mutates a message once it is published.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "livgm/core/stamp.hpp"

namespace livgm::core {

struct Header {
    Stamp stamp;        // measurement time on the rig clock (MCAP publishTime)
    Stamp receiveTime;  // when the host received it (MCAP logTime)
    std::string frameId;
};

// One LiDAR return with the per-point fields of /livox/lidar.
struct LidarPoint {
    float x = 0, y = 0, z = 0;  // metres, sensor frame
    float intensity = 0;        // reflectivity, 0..255
    uint8_t tag = 0;            // Livox return tag bits
    uint8_t line = 0;           // laser index
    uint32_t offsetNs = 0;      // measurement time minus the cloud's stamp
};

// One scan. header.stamp is the time of the first point (DESIGN.md §4).
struct PointCloud {
    Header header;
    std::vector<LidarPoint> points;
    uint32_t packets = 0;      // datagrams the points came in (0 when not from packets)
    uint32_t lostPackets = 0;  // gaps the driver saw while assembling this scan
};

struct Vector3 {
    double x = 0, y = 0, z = 0;
};

struct Imu {
    Header header;
    Vector3 angularVelocity;     // rad/s
    Vector3 linearAcceleration;  // m/s², specific force (gravity included)
    // Per ROS convention a covariance whose first element is -1 means "not provided".
    std::array<double, 9> angularVelocityCovariance{};
    std::array<double, 9> linearAccelerationCovariance{};
};

struct Image {
    Header header;
    uint32_t width = 0;
    uint32_t height = 0;
    std::string encoding;  // ROS names: bayer_rggb8, mono8, rgb8, 16UC1, ...
    uint32_t step = 0;     // bytes per row
    std::vector<uint8_t> data;
};

struct CompressedImage {
    Header header;
    std::string format;  // "jpeg", "png"
    std::vector<uint8_t> data;
};

struct CameraInfo {
    Header header;
    uint32_t width = 0;
    uint32_t height = 0;
    std::string distortionModel;  // "plumb_bob" (k1 k2 p1 p2 k3) or "equidistant"
    std::vector<double> d;
    std::array<double, 9> k{};
    std::array<double, 9> r{};
    std::array<double, 12> p{};
};

// Health of a LiDAR as its driver sees it: the device's own status word decoded, its
// connection, and the driver's counters. Published on <prefix>/status about once a second and
// whenever something changes.
struct LidarStatus {
    Header header;
    std::string device;  // the broadcast code (serial number)
    bool connected = false;
    uint8_t workState =
        255;  // 0 initialising, 1 normal, 2 power-saving, 3 standby, 4 error, 255 unknown
    uint8_t initProgress = 0;  // percent, while initialising
    uint32_t statusWord = 0;   // raw, as the device sent it
    uint8_t temperature = 0;   // 0 normal, 1 high or low, 2 extremely high or low
    uint8_t voltage = 0;       // 0 normal, 1 high, 2 extremely high
    uint8_t motor = 0;         // 0 normal, 1 warning, 2 error
    uint8_t dirty = 0;         // 0 clean, 1 dirty or blocked
    bool firmwareError = false;
    bool ppsOk = false;
    bool ptpOk = false;
    bool fanWarning = false;
    bool selfHeating = false;
    bool endOfLife = false;
    uint8_t timeSyncSource = 0;    // 0 none, 1 PTP, 2 GPS, 3 PPS, 4 abnormal (source lost)
    uint8_t systemStatus = 0;      // 0 normal, 1 warning, 2 error
    uint8_t timestampType = 0;     // of the last data packet: 0 none, 1 PTP, 3 GPS, 4 PPS
    int64_t lastDeviceTimeNs = 0;  // raw device time of the last data packet
    uint64_t packets = 0;
    uint64_t points = 0;
    uint64_t lostPackets = 0;
    uint64_t strangerDatagrams = 0;   // from an address other than the connected device
    uint64_t malformedDatagrams = 0;  // bad CRC, truncated, wrong length, unknown type
    uint64_t reconnects = 0;
};

// Health of a camera as its driver sees it (drivers/camera), about once a second. The last
// frame's raw times stay here so that a later match against trigger edges can be audited.
struct CameraStatus {
    Header header;
    std::string device;        // vendor, model and serial as the camera reports them
    bool connected = false;
    std::string triggerMode;   // free | software | line0
    uint64_t frames = 0;       // published as good
    uint64_t completed = 0;    // buffers the stream completed (Aravis's count)
    uint64_t failures = 0;     // buffers the stream failed
    uint64_t underruns = 0;    // frames lost for want of a free buffer
    uint64_t missingFrames = 0;  // frame ids that never arrived (GigE Vision)
    uint64_t timeouts = 0;     // buffers by status: timed out, missing packets, aborted,
    uint64_t missingPacketFrames = 0;  // wrong size; none of them is published
    uint64_t aborted = 0;
    uint64_t sizeMismatches = 0;
    uint64_t malformed = 0;    // complete but unusable: short, another pixel format or size
    uint64_t missingPackets = 0;  // GigE Vision packets never received, and resent on request
    uint64_t resentPackets = 0;
    uint64_t reconnects = 0;
    uint32_t lastFrameId = 0;
    int64_t lastDeviceTimeNs = 0;   // the camera's own timestamp of the last frame
    int64_t lastReceiveTimeNs = 0;  // when the host had its first packet (rig time)
    int64_t clockOffsetNs = 0;      // rig time minus device time, as the clock model has it
    double temperatureC = 0;        // NaN where the camera reports none
    std::string lastError;
    uint64_t resendRequests = 0;  // packets asked for again; resentPackets: those that came
};

// The buffers a camera's stream failed (timed out, missing packets, aborted, wrong size): the one
// sum that the driver's counters, `livgm log info` and the tests all mean by "failed".
uint64_t failedBuffers(const CameraStatus& status);

// The raw times of one camera frame, beside each image with its stamp (drivers/camera).
struct FrameInfo {
    Header header;
    uint32_t frameId = 0;         // the camera's (GigE Vision: 16 bits, 0 never used)
    int64_t deviceTimeNs = 0;     // the camera's own timestamp
    int64_t firstPacketTimeNs = 0;  // when the host had its first packet (rig time)
    int64_t clockOffsetNs = 0;    // what the clock model added to the device time
    // On the hardware trigger: whether the stamp is the edge's that exposed it, and which edge.
    bool triggerMatched = false;
    uint32_t triggerSequence = 0;
};

// How one scan was assembled: published beside each scan with the same stamp.
struct ScanInfo {
    Header header;
    uint32_t points = 0;
    uint32_t packets = 0;
    uint32_t lostPackets = 0;  // packets missing inside or just before this scan
};

// One edge of a sync line (/sync/trigger): an edge the sync service generated (the camera
// trigger, the PPS) with the time it was measured at, or one it captured on an input line.
struct TriggerEvent {
    Header header;           // stamp: the edge in rig time
    std::string line;        // the rig file's name for the line: camera_trigger, pps, exposure, ...
    uint8_t edge = 1;        // 1 rising, 2 falling
    uint32_t sequence = 0;   // per line and edge kind, from 1 at the service's start
    int64_t rawTimeNs = 0;   // in the line's own clock: the kernel's event clock for a captured
                             // edge, the planned rig time for a generated one
    bool generated = false;
};

// One device clock's model as the sync service has it (core/clock_model.hpp).
struct ClockState {
    std::string name;
    bool valid = false;
    int64_t offsetNs = 0;
    int64_t referenceDeviceNs = 0;
    double driftPpm = 0;
    double uncertaintyNs = 0;  // -1 while fewer than three windows
    uint64_t pairs = 0;
    uint64_t outliers = 0;
    uint64_t resets = 0;
};

// The sync service's state (/sync/status), about once a second.
struct SyncStatus {
    Header header;
    std::vector<ClockState> clocks;
    // Generated edges: how many, how late against their schedule, and whether the generator
    // runs at real-time priority (SCHED_FIFO).
    bool realtimePriority = false;
    uint64_t triggerEdges = 0;
    uint64_t ppsEdges = 0;
    uint64_t nmeaSentences = 0;
    uint64_t missedEdges = 0;    // edges whose time had passed when the generator woke
    int64_t lastLatenessNs = 0;
    int64_t maxLatenessNs = 0;
    uint64_t capturedEdges = 0;
    // Camera frames against trigger edges.
    uint64_t framesMatched = 0;
    uint64_t framesUnmatched = 0;
    // PTP (linuxptp's ptp4l, through its management socket).
    bool ptpEnabled = false;
    bool ptpReachable = false;   // ptp4l answered
    std::string ptpPortState;    // MASTER, SLAVE, LISTENING, UNCALIBRATED, FAULTY, ...
    bool ptpMasterPresent = false;
    int64_t ptpOffsetNs = 0;     // offsetFromMaster
    int64_t ptpPathDelayNs = 0;  // meanPathDelay
    std::string lastError;
};

// Health of an IMU on a CAN bus as its driver sees it (drivers/canimu), about once a second.
struct ImuStatus {
    Header header;
    std::string device;    // interface and protocol preset: "can0 mm7.10"
    bool connected = false;  // frames arriving; lost after the rig file's silence
    std::string busState;  // error-active | error-warning | error-passive | bus-off
    uint64_t samples = 0;            // published
    uint64_t frames = 0;             // data frames of the preset's IDs
    uint64_t incompleteSamples = 0;  // dropped: a frame missing, out of order or of another counter
    uint64_t wrongLengthFrames = 0;  // a preset ID with the wrong DLC
    uint64_t unknownFrames = 0;      // IDs the preset does not use, and datagrams that are no frame
    uint64_t zeroSamples = 0;        // all raw zeros (the sensor starting): dropped
    uint64_t flaggedSamples = 0;     // status bits set: initialising published flagged, else dropped
    uint64_t errorFrames = 0;
    uint64_t busOffs = 0;
    uint64_t restarts = 0;
    uint64_t overflows = 0;          // controller receive or transmit buffer overflows
    uint64_t lostLinks = 0;          // silences and unplugs that made it lost
    uint8_t lastStatusBits = 0;      // 0x1 unavailable, 0x2 signal failure, 0x4 initialising
    double temperatureC = 0;         // NaN where the sensor reports none
    int64_t lastReceiveTimeNs = 0;   // the last frame's kernel receive time (rig time)
    std::string lastError;
};

// What the bus carries: a topic and one immutable, shared payload.
using Payload = std::variant<std::shared_ptr<const PointCloud>, std::shared_ptr<const Imu>,
                             std::shared_ptr<const Image>, std::shared_ptr<const CompressedImage>,
                             std::shared_ptr<const CameraInfo>, std::shared_ptr<const LidarStatus>,
                             std::shared_ptr<const ScanInfo>, std::shared_ptr<const CameraStatus>,
                             std::shared_ptr<const FrameInfo>, std::shared_ptr<const TriggerEvent>,
                             std::shared_ptr<const SyncStatus>, std::shared_ptr<const ImuStatus>>;

struct Message {
    std::string topic;
    Payload payload;

    const Header& header() const;
};

// The heap bytes a message's payload holds (points, pixels): what a queue's memory budget counts.
size_t payloadBytes(const Message& message);

}  // namespace livgm::core
