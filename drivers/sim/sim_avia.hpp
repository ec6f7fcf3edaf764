// SPDX-License-Identifier: MIT
// SimAvia: a simulated Livox Avia that speaks Livox SDK 1 on real UDP sockets, so any SDK 1
// host (ours or the vendor's) can connect to it: broadcasts, handshake, commands, heartbeat
// states, and points and IMU at the device's real rates, measured in the analytic world.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "../livox/commands.hpp"
#include "../livox/control_frame.hpp"
#include "../livox/data_packet.hpp"
#include "../net/udp_socket.hpp"
#include "avia_firmware.hpp"
#include "avia_scan_model.hpp"
#include "sim_imu.hpp"
#include "livgm/drivers/simulated_avia.hpp"

namespace livgm::drivers::sim {

struct SimAviaOptions {
    std::string name = "avia-sim";
    uint32_t ip = 0x7F000002;                                 // binds <ip>:65000
    std::string broadcastCode = "SIMAVIA00000001";            // 15 characters
    net::Endpoint host{0x7F000001, livox::kDiscoveryPort};    // where broadcasts go
    livox::ReturnMode returnMode = livox::ReturnMode::First;  // until the host sets one
    double initSeconds = 2;
    livox::TimestampType timeSync = livox::TimestampType::NoSync;
    // Without this, the simulator refuses to send anywhere but 127.0.0.0/8.
    bool allowNonLoopback = false;
    // How long the device waits for a heartbeat before it drops the host and broadcasts again.
    std::chrono::milliseconds hostTimeout{5000};
    // How long a reboot keeps it silent before it broadcasts again.
    double bootSeconds = 1;
    core::Extrinsic extrinsic;
    double rangeNoiseM = 0.02;
    // With timeSync Pps: the PPS is the sync service's `pps` line (its rising edges on
    // /sync/trigger), as the rig wires it to the Avia's sync input; without edges for 1.5 s the
    // device counts from power-up again and reports its time sync abnormal. Otherwise the PPS is
    // assumed on every whole second of rig time.
    bool ppsFromSync = false;
    core::SimulatedClock clock;  // its free-running clock (time_sync none) against rig time
    bool imuNoise = false;       // the IMU with the BMI088's white noise, or the exact motion
    core::ImuTurnOnBias imuBias;  // the IMU's offsets, with either
};

// Thread-safe: the fault controls may be called from any thread while it runs.
class SimAvia final : public SimulatedAvia {
  public:
    SimAvia(SimAviaOptions options, std::shared_ptr<const World> world);
    ~SimAvia() override;

    const std::string& name() const override { return options_.name; }
    core::Status configure(core::Bus& bus) override;  // binds the sockets; publishes nothing
    core::Status start() override;
    core::Status stop() override;
    DeviceState state() const override { return state_.load(); }
    std::map<std::string, uint64_t> counters() const override;

    // Faults a field engineer meets, for tests.
    void setErrorState(bool error) override { errorState_ = error; }
    void setTimeSyncLost(bool lost) override { timeSyncLost_ = lost; }
    void dropPointPackets(uint32_t count) override { toDrop_ += count; }
    bool hostConnected() const override { return connected_.load(); }
    bool sampling() const override { return sampling_.load(); }

  private:
    void controlLoop();
    void dataLoop();
    void handleCommand(const livox::ControlFrame& frame, const net::Endpoint& from);
    void apply(const CommandOutcome& outcome);
    void sendAck(const livox::ControlFrame& request, std::vector<uint8_t> payload,
                 const net::Endpoint& to);
    uint32_t statusWord() const;
    // Push Abnormal Status (general 0x07) while the status word reports a warning or an error.
    void pushAbnormalStatus(std::chrono::steady_clock::time_point now);
    // A reboot: the host is dropped, the device goes silent, then comes back on its stored IP.
    void reboot();
    // What the data thread reads from the session once per pass.
    struct DataSnapshot {
        AviaSessionSettings session;
        uint8_t slot;
        uint8_t scanPattern;
        bool measuring;
        net::Endpoint data, imu;
    };
    DataSnapshot snapshot() const;
    void sendPoints(const DataSnapshot& s, core::Stamp packetStart);
    void sendImu(const DataSnapshot& s, core::Stamp t);
    void stamp(livox::PacketHeader& header, core::Stamp t) const;
    bool mayReach(uint32_t address) const;

    const SimAviaOptions options_;
    ScanModel model_;
    ImuMeasurementModel imuModel_;  // the data loop's alone: its noise has state
    std::atomic<DeviceState> state_{DeviceState::Unconfigured};
    std::atomic<bool> stop_{false};
    std::thread control_, data_;
    // The data thread sends on dataSocket_ under socketMutex_, so a reboot may rebind both.
    std::mutex socketMutex_;
    net::UdpSocket commandSocket_, dataSocket_;
    uint32_t boundIp_;
    const core::Stamp powerOn_;

    mutable std::mutex mutex_;  // guards the host session and the firmware below
    AviaFirmware firmware_;
    net::Endpoint hostData_, hostImu_, hostCommand_;
    std::chrono::steady_clock::time_point lastHeartbeat_{};
    std::optional<std::chrono::steady_clock::time_point> rebootAt_;
    std::chrono::steady_clock::time_point silentUntil_{};
    uint16_t broadcastSequence_ = 0;
    uint16_t pushSequence_ = 0;
    uint32_t lastPushedWord_ = 0;
    std::chrono::steady_clock::time_point nextPush_{};
    // The last update-UTC command: the UTC it named for the PPS edge before it arrived.
    struct UtcLatch {
        int64_t utcNs;
        int64_t edgeNs;  // rig time of that edge
    };
    mutable std::mutex utcMutex_;  // guards utc_: the data thread stamps with it
    std::optional<UtcLatch> utc_;

    std::atomic<bool> connected_{false};
    std::atomic<bool> sampling_{false};
    std::atomic<bool> errorState_{false};
    std::atomic<bool> timeSyncLost_{false};
    // The PPS input (ppsFromSync): the latest two rising edges seen, rig ns (0: none).
    std::shared_ptr<core::MessageQueue> ppsInput_;
    std::atomic<int64_t> lastPps_{0};
    std::atomic<int64_t> previousPps_{0};
    void takePpsEdges();
    // The PPS edge a packet measured at `t` counts from: the sync service's edges with
    // ppsFromSync, else every whole second; empty while the input is silent or absent.
    std::optional<int64_t> ppsEdgeFor(core::Stamp t) const;
    std::atomic<uint32_t> toDrop_{0};
    std::atomic<uint64_t> broadcasts_{0}, packets_{0}, imuPackets_{0}, commands_{0}, badFrames_{0};
    std::atomic<uint64_t> refused_{0}, badLength_{0}, unsupported_{0}, unknown_{0}, ignored_{0};
    std::atomic<uint64_t> abnormalPushes_{0}, reboots_{0};
    uint64_t shot_ = 0;  // data thread only
    uint8_t patternInUse_ = 0;  // data thread only
};

}  // namespace livgm::drivers::sim

namespace livgm::drivers {

// For the factory: a simulated Avia in a world other drivers share.
core::Result<std::unique_ptr<SimulatedAvia>> createSimulatedAvia(
    const SimulatedAviaSpec& spec, std::shared_ptr<const sim::World> world);

}  // namespace livgm::drivers
