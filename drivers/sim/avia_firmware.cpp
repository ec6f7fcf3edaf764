// SPDX-License-Identifier: MIT
#include "avia_firmware.hpp"

#include <algorithm>
#include <cmath>

#include "../livox/data_packet.hpp"
#include "../livox/little_endian.hpp"

namespace livgm::drivers::sim {

using namespace livox;

namespace {

template <typename T>
void put(std::vector<uint8_t>& out, T v) { appendLittleEndian(out, v); }

template <typename T>
T get(std::span<const uint8_t> p, size_t at) { return readLittleEndian<T>(p.data() + at); }

CommandOutcome outcome(std::vector<uint8_t> ack, CommandVerdict verdict, CommandEffect effect) {
    CommandOutcome out;
    out.ack = std::move(ack), out.verdict = verdict, out.effect = effect;
    return out;
}

CommandOutcome done(std::vector<uint8_t> ack, CommandEffect effect = CommandEffect::None) {
    return outcome(std::move(ack), CommandVerdict::Done, effect);
}

// A failure keeps the command's ACK length, every field after the return code zero: the
// vendor SDK reads a reply's fields without checking its length, so a short failure would
// hand its caller whatever lies past the datagram.
CommandOutcome failure(CommandVerdict why, int ackBytes) {
    std::vector<uint8_t> ack(static_cast<size_t>(std::max(ackBytes, 1)), 0);
    ack[0] = 1;
    return outcome(std::move(ack), why, CommandEffect::None);
}

// The configuration replies: return code, the first key in error, its error code.
std::vector<uint8_t> configHeader(config::KeyError error, uint16_t key) {
    std::vector<uint8_t> ack = {static_cast<uint8_t>(error == config::KeyError::None ? 0 : 1)};
    put<uint16_t>(ack, error == config::KeyError::None ? 0 : key);
    ack.push_back(static_cast<uint8_t>(error));
    return ack;
}

CommandOutcome configFailure(CommandVerdict why, config::KeyError error, uint16_t key) {
    return outcome(configHeader(error, key), why, CommandEffect::None);
}

uint8_t* configValue(AviaStoredSettings& s, uint16_t key) {
    switch (key) {
        case config::kHighSensitivity: return &s.highSensitivity;
        case config::kScanPattern: return &s.scanPattern;
        case config::kSlot: return &s.slot;
        default: return nullptr;
    }
}

bool validConfigValue(uint16_t key, uint8_t v) {
    // Slot numbers 1–9, as Livox Viewer offers them for the Avia [unverified].
    return key == config::kSlot ? v >= 1 && v <= 9 : v <= 1;
}

}  // namespace

const std::vector<AviaCommand>& aviaCommands() {
    // Sizes from livox-sdk1-protocol.md §5 and the SDK's packed structs; which commands the
    // Avia lacks, from the SDK's own device checks (rain/fog on the Mid-40 only, the fan
    // commands refused for the Mid-40, Mid-70 and Avia).
    static const std::vector<AviaCommand> table = {
        {0, general::kHandshake, "handshake", 10, 1, true},
        {0, general::kDeviceInfo, "query device info", 0, 5, true},
        {0, general::kHeartbeat, "heartbeat", 0, 7, true},
        {0, general::kSampling, "start/stop sampling", 1, 1, true},
        {0, general::kCoordinateSystem, "coordinate system", 1, 1, true},
        {0, general::kDisconnect, "disconnect", 0, 1, true},
        {0, general::kSetIp, "set IP mode and address", 13, 1, true},
        {0, general::kGetIp, "get IP information", 0, 14, true},
        {0, general::kReboot, "reboot", 2, 1, true},
        {0, general::kWriteConfig, "write configuration parameters", -1, 4, true},
        {0, general::kReadConfig, "read configuration parameters", -1, -1, true},
        {0, general::kResetConfig, "reset configuration parameters", -1, 4, true},
        {1, lidar::kSetMode, "set mode", 1, 1, true},
        {1, lidar::kWriteExtrinsic, "write extrinsic", 24, 1, true},
        {1, lidar::kReadExtrinsic, "read extrinsic", 0, 25, true},
        {1, lidar::kRainFog, "rain/fog suppression", 1, 1, false},
        {1, lidar::kSetFan, "fan on/off", 1, 1, false},
        {1, lidar::kGetFan, "get fan state", 0, 2, false},
        {1, lidar::kSetReturnMode, "set return mode", 1, 1, true},
        {1, lidar::kGetReturnMode, "get return mode", 0, 2, true},
        {1, lidar::kSetImuRate, "set IMU push frequency", 1, 1, true},
        {1, lidar::kGetImuRate, "get IMU push frequency", 0, 2, true},
        {1, lidar::kUtcTime, "update UTC sync time", 8, 1, true},
    };
    return table;
}

const AviaCommand* findAviaCommand(uint8_t set, uint8_t id) {
    for (const auto& c : aviaCommands())
        if (c.set == set && c.id == id) return &c;
    return nullptr;
}

AviaFirmware::AviaFirmware(AviaStoredSettings stored, AviaSessionSettings powerUp,
                           double initSeconds)
    : factory_(stored), stored_(stored), powerUp_(powerUp), session_(powerUp),
      initSeconds_(initSeconds) {}

void AviaFirmware::powerUp() {
    session_ = powerUp_;
    transitionStart_ = transitionEnd_ = {};
}

void AviaFirmware::startTransition(FirmwareClock::time_point now, double seconds) {
    transitionStart_ = now;
    transitionEnd_ = now + std::chrono::duration_cast<FirmwareClock::duration>(
                               std::chrono::duration<double>(seconds));
}

WorkState AviaFirmware::workState(FirmwareClock::time_point now, bool error) const {
    if (error) return WorkState::Error;
    if (now < transitionEnd_) return WorkState::Initialising;
    return session_.mode;
}

uint8_t AviaFirmware::progress(FirmwareClock::time_point now) const {
    const double total = std::chrono::duration<double>(transitionEnd_ - transitionStart_).count();
    if (total <= 0 || now >= transitionEnd_) return 100;
    const double done = std::chrono::duration<double>(now - transitionStart_).count();
    return static_cast<uint8_t>(std::clamp(100 * done / total, 0.0, 99.0));
}

bool AviaFirmware::measuring(FirmwareClock::time_point now, bool error) const {
    const WorkState s = workState(now, error);
    return s == WorkState::Normal || s == WorkState::Error;
}

CommandOutcome AviaFirmware::handle(const ControlFrame& f, const DeviceInputs& in) {
    const AviaCommand* command = findAviaCommand(f.commandSet, f.commandId);
    if (!command) {
        // The hub set exists in SDK 1 but not on a LiDAR; anything else is not SDK 1 at all.
        return failure(f.commandSet == 2 ? CommandVerdict::Unsupported : CommandVerdict::Unknown, 1);
    }
    if (!command->supported) return failure(CommandVerdict::Unsupported, 1);
    if (command->requestBytes >= 0 && f.payload.size() != static_cast<size_t>(command->requestBytes))
        return failure(CommandVerdict::BadLength, command->ackBytes);
    return f.commandSet == 0 ? general(f, in) : lidar(f, in);
}

CommandOutcome AviaFirmware::general(const ControlFrame& f, const DeviceInputs& in) {
    const auto& p = f.payload;
    switch (f.commandId) {
        case general::kHandshake: {
            CommandOutcome out = done({0}, CommandEffect::Connect);
            out.handshake = *decodeHandshake(p);
            startTransition(in.now, initSeconds_);
            return out;
        }
        case general::kDeviceInfo:
            return done({0, 3, 8, 0, 0});  // firmware 03.08.00.00
        case general::kHeartbeat: {
            const WorkState s = workState(in.now, in.error);
            std::vector<uint8_t> ack = {0, static_cast<uint8_t>(s), 0};
            put<uint32_t>(ack, s == WorkState::Initialising ? progress(in.now) : in.statusWord);
            return done(std::move(ack));
        }
        case general::kSampling:
            if (p[0] > 1) return failure(CommandVerdict::Refused, 1);
            if (p[0] == 0) return done({0}, CommandEffect::StopSampling);
            if (workState(in.now, in.error) != WorkState::Normal) return failure(CommandVerdict::Refused, 1);
            return done({0}, CommandEffect::StartSampling);
        case general::kCoordinateSystem:
            if (p[0] > 1) return failure(CommandVerdict::Refused, 1);
            session_.spherical = p[0] == 1;
            return done({0});
        case general::kDisconnect:
            return done({0}, CommandEffect::Disconnect);
        case general::kSetIp: {
            if (p[0] > 1) return failure(CommandVerdict::Refused, 1);
            stored_.ipMode = p[0];
            // A dynamic request carries no address worth keeping (the SDK leaves it unset).
            if (p[0] == 1) {
                std::copy(p.begin() + 1, p.begin() + 5, stored_.ip.begin());
                std::copy(p.begin() + 5, p.begin() + 9, stored_.netmask.begin());
                std::copy(p.begin() + 9, p.begin() + 13, stored_.gateway.begin());
            }
            return done({0});
        }
        case general::kGetIp: {
            std::vector<uint8_t> ack = {0, stored_.ipMode};
            for (const auto* field : {&stored_.ip, &stored_.netmask, &stored_.gateway})
                ack.insert(ack.end(), field->begin(), field->end());
            return done(std::move(ack));
        }
        case general::kReboot: {
            CommandOutcome out = done({0}, CommandEffect::Reboot);
            out.rebootDelay = std::chrono::milliseconds(get<uint16_t>(p, 0));
            return out;
        }
        case general::kWriteConfig: return writeConfig(p);
        case general::kReadConfig: return readConfig(p);
        case general::kResetConfig: return resetConfig(p);
        default: return failure(CommandVerdict::Unknown, 1);
    }
}

CommandOutcome AviaFirmware::lidar(const ControlFrame& f, const DeviceInputs& in) {
    const auto& p = f.payload;
    switch (f.commandId) {
        case lidar::kSetMode: {
            if (p[0] < 1 || p[0] > 3) return failure(CommandVerdict::Refused, 1);
            const auto mode = static_cast<WorkState>(p[0]);
            // Back to normal, the motor spins up again: the heartbeat shows the switch as
            // initialising with its progress, as the SDK's state union describes.
            if (mode == WorkState::Normal && session_.mode != WorkState::Normal)
                startTransition(in.now, initSeconds_ / 2);
            session_.mode = mode;
            return done({0});
        }
        case lidar::kWriteExtrinsic: {
            AviaExtrinsic e{get<float>(p, 0), get<float>(p, 4), get<float>(p, 8),
                            get<int32_t>(p, 12), get<int32_t>(p, 16), get<int32_t>(p, 20)};
            if (!std::isfinite(e.rollDeg) || !std::isfinite(e.pitchDeg) || !std::isfinite(e.yawDeg))
                return failure(CommandVerdict::Refused, 1);
            stored_.extrinsic = e;
            return done({0});
        }
        case lidar::kReadExtrinsic: {
            const AviaExtrinsic& e = stored_.extrinsic;
            std::vector<uint8_t> ack = {0};
            for (float v : {e.rollDeg, e.pitchDeg, e.yawDeg}) put<float>(ack, v);
            for (int32_t v : {e.xMm, e.yMm, e.zMm}) put<int32_t>(ack, v);
            return done(std::move(ack));
        }
        case lidar::kSetReturnMode:
            if (p[0] > static_cast<uint8_t>(ReturnMode::Triple)) return failure(CommandVerdict::Refused, 1);
            session_.returnMode = p[0];
            return done({0});
        case lidar::kGetReturnMode:
            return done({0, session_.returnMode});
        case lidar::kSetImuRate:
            if (p[0] > 1) return failure(CommandVerdict::Refused, 1);
            session_.imuOn = p[0] == 1;
            return done({0});
        case lidar::kGetImuRate:
            return done({0, static_cast<uint8_t>(session_.imuOn)});
        case lidar::kUtcTime: {
            const auto utc = decodeUtcTime(std::span<const uint8_t, 8>(p.data(), 8));
            if (!utc) return failure(CommandVerdict::Refused, 1);
            CommandOutcome out = done({0}, CommandEffect::UtcSync);
            out.utcNs = *utc;
            return out;
        }
        default: return failure(CommandVerdict::Unknown, 1);
    }
}

CommandOutcome AviaFirmware::writeConfig(std::span<const uint8_t> p) {
    // A list of {key u16, length u16, value}: every entry is checked before any is applied.
    std::vector<std::pair<uint8_t*, uint8_t>> writes;
    size_t at = 0;
    while (at < p.size()) {
        if (p.size() - at < 4) return configFailure(CommandVerdict::BadLength, config::KeyError::CountMismatch, 0);
        const auto key = get<uint16_t>(p, at), length = get<uint16_t>(p, at + 2);
        if (p.size() - at - 4 < length)
            return configFailure(CommandVerdict::BadLength, config::KeyError::BadValueLength, key);
        uint8_t* target = configValue(stored_, key);
        if (!target) return configFailure(CommandVerdict::Refused, config::KeyError::Unsupported, key);
        if (length != 1) return configFailure(CommandVerdict::Refused, config::KeyError::BadValueLength, key);
        if (!validConfigValue(key, p[at + 4]))
            return configFailure(CommandVerdict::Refused, config::KeyError::BadValue, key);
        writes.emplace_back(target, p[at + 4]);
        at += 4 + length;
    }
    if (writes.empty()) return configFailure(CommandVerdict::BadLength, config::KeyError::CountMismatch, 0);
    for (auto [target, value] : writes) *target = value;
    return done(configHeader(config::KeyError::None, 0));
}

CommandOutcome AviaFirmware::readConfig(std::span<const uint8_t> p) {
    // count u8, then that many keys; the reply lists {key, length, value} for each.
    if (p.empty() || p[0] == 0 || p.size() != 1 + 2u * p[0])
        return configFailure(CommandVerdict::BadLength, config::KeyError::CountMismatch, 0);
    std::vector<uint8_t> values;
    for (size_t k = 0; k < p[0]; ++k) {
        const auto key = get<uint16_t>(p, 1 + 2 * k);
        const uint8_t* value = configValue(stored_, key);
        if (!value) return configFailure(CommandVerdict::Refused, config::KeyError::Unsupported, key);
        put<uint16_t>(values, key);
        put<uint16_t>(values, 1);
        values.push_back(*value);
    }
    std::vector<uint8_t> ack = configHeader(config::KeyError::None, 0);
    ack.insert(ack.end(), values.begin(), values.end());
    return done(std::move(ack));
}

CommandOutcome AviaFirmware::resetConfig(std::span<const uint8_t> p) {
    // flag u8 (0 every key, 1 the listed ones), count u8, keys. The SDK's "reset all" sends
    // its packed struct: flag 0, count 0 and one unused key, 4 bytes.
    if (p.size() < 2) return configFailure(CommandVerdict::BadLength, config::KeyError::CountMismatch, 0);
    if (p[0] > 1) return configFailure(CommandVerdict::Refused, config::KeyError::BadValue, 0);
    AviaStoredSettings factory = factory_;
    if (p[0] == 0) {
        if (p.size() != 2 && p.size() != 4)
            return configFailure(CommandVerdict::BadLength, config::KeyError::CountMismatch, 0);
        for (uint16_t key : {config::kHighSensitivity, config::kScanPattern, config::kSlot})
            *configValue(stored_, key) = *configValue(factory, key);
        return done(configHeader(config::KeyError::None, 0));
    }
    if (p[1] == 0 || p.size() != 2 + 2u * p[1])
        return configFailure(CommandVerdict::BadLength, config::KeyError::CountMismatch, 0);
    for (size_t k = 0; k < p[1]; ++k) {
        const auto key = get<uint16_t>(p, 2 + 2 * k);
        if (!configValue(stored_, key))
            return configFailure(CommandVerdict::Refused, config::KeyError::Unsupported, key);
    }
    for (size_t k = 0; k < p[1]; ++k) {
        const auto key = get<uint16_t>(p, 2 + 2 * k);
        *configValue(stored_, key) = *configValue(factory, key);
    }
    return done(configHeader(config::KeyError::None, 0));
}

}  // namespace livgm::drivers::sim
