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

// What the bus carries: a topic and one immutable, shared payload.
using Payload = std::variant<std::shared_ptr<const PointCloud>, std::shared_ptr<const Imu>,
                             std::shared_ptr<const Image>, std::shared_ptr<const CompressedImage>,
                             std::shared_ptr<const CameraInfo>>;

struct Message {
    std::string topic;
    Payload payload;

    const Header& header() const;
};

}  // namespace livgm::core
