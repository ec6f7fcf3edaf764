// SPDX-License-Identifier: MIT
#include "control_frame.hpp"

#include "little_endian.hpp"
#include "livox_crc.hpp"

namespace livgm::drivers::livox {
namespace {

void putU16(std::vector<uint8_t>& out, uint16_t v) { appendLittleEndian(out, v); }

uint16_t getU16(std::span<const uint8_t> b, size_t at) { return readLittleEndian<uint16_t>(b.data() + at); }

}  // namespace

std::vector<uint8_t> encodeFrame(const ControlFrame& frame) {
    std::vector<uint8_t> out;
    out.reserve(kFrameOverhead + frame.payload.size());
    out.push_back(kStartOfFrame);
    out.push_back(1);  // protocol version, as the vendor SDK writes it
    putU16(out, static_cast<uint16_t>(kFrameOverhead + frame.payload.size()));
    out.push_back(static_cast<uint8_t>(frame.type));
    putU16(out, frame.sequence);
    putU16(out, crc16(std::span(out).first(7)));
    out.push_back(frame.commandSet);
    out.push_back(frame.commandId);
    out.insert(out.end(), frame.payload.begin(), frame.payload.end());
    const uint32_t crc = crc32(out);
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(crc >> (8 * i)));
    return out;
}

const char* toString(FrameError error) {
    switch (error) {
        case FrameError::None: return "ok";
        case FrameError::TooShort: return "shorter than a frame header";
        case FrameError::BadStart: return "does not start with 0xAA";
        case FrameError::BadHeaderCrc: return "header CRC16 mismatch";
        case FrameError::BadLength: return "length field disagrees with the datagram size";
        case FrameError::BadFrameCrc: return "frame CRC32 mismatch";
        case FrameError::BadType: return "unknown frame type";
    }
    return "unknown";
}

FrameError parseFrame(std::span<const uint8_t> d, ControlFrame& frame) {
    if (d.size() < kFrameOverhead) return FrameError::TooShort;
    if (d[0] != kStartOfFrame) return FrameError::BadStart;
    if (crc16(d.first(7)) != getU16(d, 7)) return FrameError::BadHeaderCrc;
    const uint16_t length = getU16(d, 2);
    if (length != d.size()) return FrameError::BadLength;
    const uint32_t stored = static_cast<uint32_t>(d[length - 4]) | (static_cast<uint32_t>(d[length - 3]) << 8) |
                            (static_cast<uint32_t>(d[length - 2]) << 16) | (static_cast<uint32_t>(d[length - 1]) << 24);
    if (crc32(d.first(length - 4)) != stored) return FrameError::BadFrameCrc;
    if (d[4] > 2) return FrameError::BadType;
    frame.type = static_cast<FrameType>(d[4]);
    frame.sequence = getU16(d, 5);
    frame.commandSet = d[9];
    frame.commandId = d[10];
    frame.payload.assign(d.begin() + 11, d.begin() + (length - 4));
    return FrameError::None;
}

}  // namespace livgm::drivers::livox
