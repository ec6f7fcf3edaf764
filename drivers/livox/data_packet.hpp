// SPDX-License-Identifier: MIT
// Point and IMU data packets of Livox SDK 1 (livox-sdk1-protocol.md §6, §8): an 18-byte header
// and records of one of the data types 0–8.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace livgm::drivers::livox {

inline constexpr size_t kPacketHeaderSize = 18;
inline constexpr int64_t kAviaPointIntervalNs = 4167;  // ≈ 1 / 240 000 s between records

enum class TimestampType : uint8_t { NoSync = 0, Ptp = 1, Reserved = 2, Gps = 3, Pps = 4 };

enum class DataType : uint8_t {
    Cartesian = 0,
    Spherical = 1,
    ExtendedCartesian = 2,
    ExtendedSpherical = 3,
    DualCartesian = 4,
    DualSpherical = 5,
    Imu = 6,
    TripleCartesian = 7,
    TripleSpherical = 8,
};

// Bytes per record and returns per record, or 0 for an unknown type.
size_t recordSize(uint8_t dataType);
int returnsPerRecord(uint8_t dataType);
// The records one packet of this type carries in the vendor's packing (96 for type 2, ...).
int recordsPerPacket(uint8_t dataType);

struct PacketHeader {
    uint8_t version = 5;
    uint8_t slot = 1;
    uint8_t id = 1;
    uint32_t statusWord = 0;
    TimestampType timestampType = TimestampType::NoSync;
    uint8_t dataType = 2;
    std::array<uint8_t, 8> timestamp{};  // raw: a u64 ns count, or the UTC layout for type 3
};

struct PacketPoint {
    float x = 0, y = 0, z = 0;  // metres, sensor frame
    uint8_t reflectivity = 0;
    uint8_t tag = 0;
    uint16_t record = 0;  // index of the record (shot) in the packet: time = stamp + record · 4167 ns
};

struct ImuRecord {
    std::array<float, 3> gyro{};    // rad/s
    std::array<float, 3> accelG{};  // in g, as the device sends it
};

enum class PacketError { None, TooShort, UnknownDataType, BadLength };
const char* toString(PacketError error);

// Decodes the header and, for point types, every return into `points` (cleared first; zero
// returns, which the device sends for "no echo", are skipped). IMU packets fill `imu`.
PacketError parseDataPacket(std::span<const uint8_t> datagram, PacketHeader& header,
                            std::vector<PacketPoint>& points, ImuRecord& imu);

// The packet's raw timestamp as nanoseconds on the device's time scale: since power-up (0),
// PTP time (1), UTC (3) or since the last PPS edge (4). False for a malformed UTC stamp.
bool deviceTimeNs(const PacketHeader& header, int64_t& ns);

// The 8-byte UTC layout (year − 2000, month, day, hour, u32 µs into the hour) of GPS-type
// stamps and of the update-UTC command, as ns since 1970. Empty when a field is out of range.
std::optional<int64_t> decodeUtcTime(std::span<const uint8_t, 8> raw);

// Writers, for the simulated Avia and for tests.
void encodePacketHeader(const PacketHeader& header, std::vector<uint8_t>& out);
void encodeUtcTimestamp(int64_t utcNs, std::array<uint8_t, 8>& raw);
void encodeU64Timestamp(uint64_t ns, std::array<uint8_t, 8>& raw);

}  // namespace livgm::drivers::livox
