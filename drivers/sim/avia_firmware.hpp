// SPDX-License-Identifier: MIT
// AviaFirmware: what a Livox Avia keeps and answers on its command port, without sockets or
// threads. It holds the device's settings and work mode, and turns every SDK 1 request into
// the ACK the device sends, with the reply layouts of shared/notes/livox-sdk1-protocol.md §5.
// SimAvia owns the sockets, the host session and the clocks, and acts on the outcome's effect;
// the fuzz target drives this class directly.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <vector>

#include "../livox/commands.hpp"
#include "../livox/control_frame.hpp"

namespace livgm::drivers::sim {

using FirmwareClock = std::chrono::steady_clock;

// The mounting the host wrote with "write extrinsic" (lidar 0x01). The device only keeps it
// for hosts to read back: the vendor's ROS driver applies it host-side when asked to.
struct AviaExtrinsic {
    float rollDeg = 0, pitchDeg = 0, yawDeg = 0;
    int32_t xMm = 0, yMm = 0, zMm = 0;
};

// Settings that survive a reboot. Which of them a real Avia keeps in flash is not published;
// the IP (which the vendor's tools set and then reboot to apply), the extrinsic and the
// configuration keys are the ones its tools present as stored on the device.
struct AviaStoredSettings {
    uint8_t ipMode = 1;  // 0 dynamic, 1 static
    std::array<uint8_t, 4> ip{}, netmask{255, 255, 255, 0}, gateway{};
    AviaExtrinsic extrinsic;
    uint8_t highSensitivity = 1;
    uint8_t scanPattern = 0;  // 0 non-repetitive (the default), 1 repetitive line
    uint8_t slot = 1;
};

// Settings a power-up resets.
struct AviaSessionSettings {
    uint8_t returnMode = 0;
    bool imuOn = false;
    bool spherical = false;
    livox::WorkState mode = livox::WorkState::Normal;  // Normal, PowerSaving or Standby
};

// How a request was answered, for the simulator's counters.
enum class CommandVerdict {
    Done,
    Refused,      // a well-formed request the device declines: a bad value, the wrong state
    BadLength,    // a payload of the wrong length for its command
    Unsupported,  // an SDK 1 command the Avia does not implement (Mid-40-only, fan, hub set)
    Unknown,      // a set or id SDK 1 does not define
};

// What SimAvia must do once the ACK is sent.
enum class CommandEffect { None, Connect, StartSampling, StopSampling, Disconnect, Reboot, UtcSync };

struct CommandOutcome {
    std::vector<uint8_t> ack;  // the ACK payload; it starts with the return code
    CommandVerdict verdict = CommandVerdict::Done;
    CommandEffect effect = CommandEffect::None;
    livox::Handshake handshake;              // Connect
    std::chrono::milliseconds rebootDelay{};  // Reboot
    int64_t utcNs = 0;                        // UtcSync: the UTC the host named
};

// The rest of the device as the firmware sees it while it answers.
struct DeviceInputs {
    FirmwareClock::time_point now;
    uint32_t statusWord = 0;
    bool error = false;  // the simulated error state
};

// One SDK 1 command as the Avia knows it: its request and ACK payload sizes (−1: variable).
struct AviaCommand {
    uint8_t set, id;
    const char* name;
    int requestBytes, ackBytes;
    bool supported;  // false: the Avia answers it with a failure
};
// Every general and LiDAR command of SDK 1 (not the device-to-host messages).
const std::vector<AviaCommand>& aviaCommands();
const AviaCommand* findAviaCommand(uint8_t set, uint8_t id);

// Thread-bound: SimAvia calls it under its session lock.
class AviaFirmware {
  public:
    // `initSeconds`: time in the initialising state after a handshake; a switch back to the
    // normal mode spins the motor up for half of it.
    AviaFirmware(AviaStoredSettings stored, AviaSessionSettings powerUp, double initSeconds);

    CommandOutcome handle(const livox::ControlFrame& request, const DeviceInputs& in);

    livox::WorkState workState(FirmwareClock::time_point now, bool error) const;
    // 0..99 while initialising or switching modes, for the heartbeat.
    uint8_t progress(FirmwareClock::time_point now) const;
    // True while the device measures: normal (or error) state, not spinning up.
    bool measuring(FirmwareClock::time_point now, bool error) const;

    // A reboot: the session settings go back to their power-up values.
    void powerUp();

    const AviaStoredSettings& stored() const { return stored_; }
    const AviaSessionSettings& session() const { return session_; }

  private:
    CommandOutcome general(const livox::ControlFrame& f, const DeviceInputs& in);
    CommandOutcome lidar(const livox::ControlFrame& f, const DeviceInputs& in);
    CommandOutcome writeConfig(std::span<const uint8_t> p);
    CommandOutcome readConfig(std::span<const uint8_t> p);
    CommandOutcome resetConfig(std::span<const uint8_t> p);
    void startTransition(FirmwareClock::time_point now, double seconds);

    const AviaStoredSettings factory_;
    AviaStoredSettings stored_;
    const AviaSessionSettings powerUp_;
    AviaSessionSettings session_;
    const double initSeconds_;
    FirmwareClock::time_point transitionStart_{}, transitionEnd_{};
};

}  // namespace livgm::drivers::sim
