// SPDX-License-Identifier: MIT
// The Livox SDK 1 commands the Avia host side and its simulator use, with their payloads
// (shared/notes/livox-sdk1-protocol.md §4–5).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace livgm::drivers::livox {

inline constexpr uint16_t kDiscoveryPort = 55000;
inline constexpr uint16_t kDeviceCommandPort = 65000;
inline constexpr uint8_t kDeviceTypeAvia = 7;

enum class CommandSet : uint8_t { General = 0, Lidar = 1 };

namespace general {
inline constexpr uint8_t kBroadcast = 0x00;
inline constexpr uint8_t kHandshake = 0x01;
inline constexpr uint8_t kDeviceInfo = 0x02;
inline constexpr uint8_t kHeartbeat = 0x03;
inline constexpr uint8_t kSampling = 0x04;
inline constexpr uint8_t kCoordinateSystem = 0x05;
inline constexpr uint8_t kDisconnect = 0x06;
inline constexpr uint8_t kAbnormalStatus = 0x07;
inline constexpr uint8_t kSetIp = 0x08;
inline constexpr uint8_t kGetIp = 0x09;
inline constexpr uint8_t kReboot = 0x0A;
inline constexpr uint8_t kWriteConfig = 0x0B;
inline constexpr uint8_t kReadConfig = 0x0C;
inline constexpr uint8_t kResetConfig = 0x0D;
}  // namespace general

namespace lidar {
inline constexpr uint8_t kSetMode = 0x00;
inline constexpr uint8_t kWriteExtrinsic = 0x01;
inline constexpr uint8_t kReadExtrinsic = 0x02;
inline constexpr uint8_t kRainFog = 0x03;
inline constexpr uint8_t kSetFan = 0x04;
inline constexpr uint8_t kGetFan = 0x05;
inline constexpr uint8_t kSetReturnMode = 0x06;
inline constexpr uint8_t kGetReturnMode = 0x07;
inline constexpr uint8_t kSetImuRate = 0x08;
inline constexpr uint8_t kGetImuRate = 0x09;
inline constexpr uint8_t kUtcTime = 0x0A;
}  // namespace lidar

enum class WorkState : uint8_t { Initialising = 0, Normal = 1, PowerSaving = 2, Standby = 3, Error = 4 };
const char* toString(WorkState state);

enum class ReturnMode : uint8_t { First = 0, Strongest = 1, Dual = 2, Triple = 3 };

// Keys of the configuration parameters (general 0x0B–0x0D) and their per-key error codes.
namespace config {
inline constexpr uint16_t kHighSensitivity = 1;  // u8: 0 off, 1 on
inline constexpr uint16_t kScanPattern = 2;      // u8: 0 non-repetitive, 1 repetitive line
inline constexpr uint16_t kSlot = 3;             // u8: the slot number
enum class KeyError : uint8_t {
    None = 0,
    Unsupported = 1,
    ExecFailed = 2,
    NotWritable = 3,
    BadValue = 4,
    BadValueLength = 5,
    ReadLengthLimit = 6,
    CountMismatch = 7,
};
}  // namespace config

struct Broadcast {
    std::string broadcastCode;  // 15 characters: the serial number plus one digit
    uint8_t deviceType = kDeviceTypeAvia;
};
std::vector<uint8_t> encodeBroadcast(const Broadcast& b);
std::optional<Broadcast> decodeBroadcast(std::span<const uint8_t> payload);

struct Handshake {
    std::array<uint8_t, 4> hostIp{};  // a.b.c.d in that order
    uint16_t dataPort = 0;
    uint16_t commandPort = 0;
    uint16_t imuPort = 0;
};
std::vector<uint8_t> encodeHandshake(const Handshake& h);
std::optional<Handshake> decodeHandshake(std::span<const uint8_t> payload);

struct Heartbeat {
    uint8_t returnCode = 0;
    WorkState state = WorkState::Initialising;
    uint8_t feature = 0;
    uint32_t progressOrStatus = 0;  // init progress 0..100 while initialising, else the status word
};
std::vector<uint8_t> encodeHeartbeatAck(const Heartbeat& h);
std::optional<Heartbeat> decodeHeartbeatAck(std::span<const uint8_t> payload);

}  // namespace livgm::drivers::livox
