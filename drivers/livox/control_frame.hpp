// SPDX-License-Identifier: MIT
// Control frames of Livox SDK 1: the command/ACK/message envelope on the command ports
// (shared/notes/livox-sdk1-protocol.md §2–3).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace livgm::drivers::livox {

enum class FrameType : uint8_t { Command = 0, Ack = 1, Message = 2 };

struct ControlFrame {
    FrameType type = FrameType::Command;
    uint16_t sequence = 0;
    uint8_t commandSet = 0;
    uint8_t commandId = 0;
    std::vector<uint8_t> payload;
};

inline constexpr size_t kFrameOverhead = 15;  // 11 header bytes + 4 CRC32 bytes
inline constexpr uint8_t kStartOfFrame = 0xAA;

std::vector<uint8_t> encodeFrame(const ControlFrame& frame);

enum class FrameError { None, TooShort, BadStart, BadHeaderCrc, BadLength, BadFrameCrc, BadType };

const char* toString(FrameError error);

// Parses one frame that fills the whole datagram. On failure `error` says why and the frame is
// left unspecified.
FrameError parseFrame(std::span<const uint8_t> datagram, ControlFrame& frame);

}  // namespace livgm::drivers::livox
