// SPDX-License-Identifier: MIT
// ROS 2 encoding of core messages: CDR payloads (XCDR1, little-endian) and the ros2msg schema
// text that lets ROS 2, Foxglove and our own reader decode them.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "livgm/core/messages.hpp"

namespace livgm::recorder {

struct Ros2Schema {
    std::string name;  // "sensor_msgs/msg/Imu"
    std::string text;  // ros2msg: the top-level .msg, then each dependency after a delimiter
};

const Ros2Schema& ros2SchemaOf(const core::Payload& payload);

std::vector<uint8_t> encodeCdr(const core::PointCloud& cloud);
std::vector<uint8_t> encodeCdr(const core::Imu& imu);
std::vector<uint8_t> encodeCdr(const core::Image& image);
std::vector<uint8_t> encodeCdr(const core::CompressedImage& image);
std::vector<uint8_t> encodeCdr(const core::CameraInfo& info);
std::vector<uint8_t> encodeCdr(const core::LidarStatus& status);
std::vector<uint8_t> encodeCdr(const core::ScanInfo& info);
std::vector<uint8_t> encodeCdr(const core::CameraStatus& status);
std::vector<uint8_t> encodeCdr(const core::ImuStatus& status);
std::vector<uint8_t> encodeCdr(const core::FrameInfo& info);
std::vector<uint8_t> encodeCdr(const core::TriggerEvent& event);
std::vector<uint8_t> encodeCdr(const core::SyncStatus& status);
std::vector<uint8_t> encodeCdr(const core::Payload& payload);

// A payload's CDR as two pieces, `head` then `tail`: for images, whose pixels end the message,
// the tail is the pixels themselves, so the log writer copies them once, straight into the
// chunk, instead of once into the CDR and again into the chunk. For the rest the tail is
// empty. The tail points into the payload: keep it alive while the pieces are used.
struct CdrPieces {
    std::vector<uint8_t> head;
    std::span<const uint8_t> tail;
};
CdrPieces encodeCdrPieces(const core::Payload& payload);

// Our own status messages are read back by `livgm log info`; empty for a malformed payload.
std::optional<core::LidarStatus> decodeLidarStatus(std::span<const uint8_t> cdr);
std::optional<core::CameraStatus> decodeCameraStatus(std::span<const uint8_t> cdr);
std::optional<core::ImuStatus> decodeImuStatus(std::span<const uint8_t> cdr);
std::optional<core::FrameInfo> decodeFrameInfo(std::span<const uint8_t> cdr);
std::optional<core::TriggerEvent> decodeTriggerEvent(std::span<const uint8_t> cdr);
std::optional<core::SyncStatus> decodeSyncStatus(std::span<const uint8_t> cdr);

// Readers for the messages this stack writes, for export and replay. A PointCloud2 must carry
// our point layout (kPointStep, DESIGN.md §5); anything else is refused.
std::optional<core::PointCloud> decodePointCloud(std::span<const uint8_t> cdr);
std::optional<core::Imu> decodeImu(std::span<const uint8_t> cdr);
std::optional<core::Image> decodeImage(std::span<const uint8_t> cdr);
std::optional<core::CompressedImage> decodeCompressedImage(std::span<const uint8_t> cdr);
std::optional<core::CameraInfo> decodeCameraInfo(std::span<const uint8_t> cdr);
std::optional<core::ScanInfo> decodeScanInfo(std::span<const uint8_t> cdr);

// Any message this stack writes, by its schema name ("sensor_msgs/msg/Imu"), with the receive
// time that CDR does not carry (the MCAP logTime): what mapping and replay read. Empty for an
// unknown schema or a malformed payload. encodeCdr() of the result gives the same bytes back
// (the fields we do not model are ones we always write as constants).
std::optional<core::Payload> decodePayload(const std::string& schemaName,
                                           std::span<const uint8_t> cdr, core::Stamp receiveTime);

// The QoS that rosbag2 stores with each channel (offered_qos_profiles): sensor data,
// best effort, volatile.
const std::string& ros2SensorQosYaml();

// The byte layout of our PointCloud2 points: x y z intensity (float32), tag line (uint8),
// t (uint32 ns since the stamp), packed.
inline constexpr uint32_t kPointStep = 22;

}  // namespace livgm::recorder
