// SPDX-License-Identifier: MIT
#include "commands.hpp"

#include "little_endian.hpp"

#include <cstring>

namespace livgm::drivers::livox {
namespace {

void putU16(std::vector<uint8_t>& out, uint16_t v) { appendLittleEndian(out, v); }
uint16_t getU16(std::span<const uint8_t> b, size_t at) { return readLittleEndian<uint16_t>(b.data() + at); }

}  // namespace

const char* toString(WorkState state) {
    switch (state) {
        case WorkState::Initialising: return "initialising";
        case WorkState::Normal: return "normal";
        case WorkState::PowerSaving: return "power-saving";
        case WorkState::Standby: return "standby";
        case WorkState::Error: return "error";
    }
    return "unknown";
}

std::vector<uint8_t> encodeBroadcast(const Broadcast& b) {
    std::vector<uint8_t> out(19, 0);
    std::memcpy(out.data(), b.broadcastCode.data(), std::min<size_t>(b.broadcastCode.size(), 15));
    out[16] = b.deviceType;
    return out;
}

std::optional<Broadcast> decodeBroadcast(std::span<const uint8_t> p) {
    if (p.size() < 19) return std::nullopt;
    Broadcast b;
    const auto* code = reinterpret_cast<const char*>(p.data());
    b.broadcastCode.assign(code, strnlen(code, 16));
    b.deviceType = p[16];
    return b;
}

std::vector<uint8_t> encodeHandshake(const Handshake& h) {
    std::vector<uint8_t> out(h.hostIp.begin(), h.hostIp.end());
    putU16(out, h.dataPort);
    putU16(out, h.commandPort);
    putU16(out, h.imuPort);
    return out;
}

std::optional<Handshake> decodeHandshake(std::span<const uint8_t> p) {
    if (p.size() < 10) return std::nullopt;
    Handshake h;
    std::copy(p.begin(), p.begin() + 4, h.hostIp.begin());
    h.dataPort = getU16(p, 4);
    h.commandPort = getU16(p, 6);
    h.imuPort = getU16(p, 8);
    return h;
}

std::vector<uint8_t> encodeHeartbeatAck(const Heartbeat& h) {
    std::vector<uint8_t> out = {h.returnCode, static_cast<uint8_t>(h.state), h.feature};
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(h.progressOrStatus >> (8 * i)));
    return out;
}

std::optional<Heartbeat> decodeHeartbeatAck(std::span<const uint8_t> p) {
    // The vendor SDK reads 7 bytes without checking; a short reply is refused here instead.
    if (p.size() < 7 || p[1] > 4) return std::nullopt;
    Heartbeat h;
    h.returnCode = p[0];
    h.state = static_cast<WorkState>(p[1]);
    h.feature = p[2];
    h.progressOrStatus = static_cast<uint32_t>(p[3]) | (static_cast<uint32_t>(p[4]) << 8) |
                         (static_cast<uint32_t>(p[5]) << 16) | (static_cast<uint32_t>(p[6]) << 24);
    return h;
}

}  // namespace livgm::drivers::livox
