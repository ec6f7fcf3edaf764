// SPDX-License-Identifier: MIT
// LivoxLidar: the host side of Livox SDK 1 for one Avia. It finds the device by its broadcast,
// handshakes, brings it up in the vendor's order, keeps it alive with heartbeats, reconnects
// when it is lost, and turns its packets into scans, IMU samples and status messages.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "../net/udp_socket.hpp"
#include "command_channel.hpp"
#include "commands.hpp"
#include "device_clock.hpp"
#include "discovery_listener.hpp"
#include "livgm/core/rig_description.hpp"
#include "livgm/drivers/device.hpp"
#include "scan_assembler.hpp"

namespace livgm::drivers::livox {

class LivoxLidar final : public Device {
  public:
    // `clock`: the model of the device's own clock (used while it has no time sync).
    LivoxLidar(const core::LidarDescription& description, std::shared_ptr<core::ClockModel> clock);
    ~LivoxLidar() override;

    const std::string& name() const override { return description_.name; }
    core::Status configure(core::Bus& bus) override;
    core::Status start() override;
    core::Status stop() override;
    DeviceState state() const override { return state_.load(); }
    std::map<std::string, uint64_t> counters() const override;
    std::string lastError() const override;

    // The connection as the I/O thread last saw it, for tests and status.
    bool isStreaming() const { return streaming_.load(); }
    // The local ports the handshake announces (valid after configure).
    uint16_t commandPort() const { return commandSocket_.local().port; }
    uint16_t dataPort() const { return dataSocket_.local().port; }

  private:
    enum class Link { Listening, Handshaking, Configuring, WaitingNormal, Streaming };

    void run();
    // Waits up to `timeoutMs` for datagrams, then handles every one waiting on both sockets.
    void pumpSockets(int timeoutMs);
    void connect(const Broadcast& broadcast, const net::Endpoint& from);
    void bringUp(size_t step);
    void onCommandDatagram(std::span<const uint8_t> datagram, const net::Endpoint& from);
    // `received`: when the kernel had it (the clock-model pair is taken against that).
    void onDataDatagram(std::span<const uint8_t> datagram, const net::Endpoint& from, core::Stamp received);
    void onHeartbeat(const std::optional<ControlFrame>& ack);
    void startSampling();
    void lose(const std::string& why);
    void stopSampling();
    void publishStatus(bool force);
    void publishScans(std::vector<std::shared_ptr<core::PointCloud>>& scans);
    void setError(const std::string& message);
    template <typename F>
    void updateStatus(F&& change);

    const core::LidarDescription description_;
    core::Bus* bus_ = nullptr;
    std::atomic<DeviceState> state_{DeviceState::Unconfigured};
    std::atomic<bool> stopRequested_{false};
    std::atomic<bool> streaming_{false};
    std::thread thread_;

    std::shared_ptr<DiscoveryListener> listener_;
    int subscription_ = 0;
    std::mutex broadcastMutex_;
    std::optional<std::pair<Broadcast, net::Endpoint>> heardBroadcast_;

    net::UdpSocket commandSocket_;
    net::UdpSocket dataSocket_;
    std::unique_ptr<CommandChannel> commands_;
    Link link_ = Link::Listening;
    net::Endpoint device_;
    std::string deviceCode_;
    Clock::time_point lastHeartbeatSent_{};
    Clock::time_point lastHeartbeatAck_{};
    Clock::time_point lastStatusPublished_{};
    bool heartbeatInFlight_ = false;

    DeviceClock clock_;
    PacketGapDetector gaps_;
    ScanAssembler assembler_;
    std::vector<PacketPoint> points_;

    mutable std::mutex statusMutex_;
    core::LidarStatus status_;
    uint64_t scans_ = 0, imuSamples_ = 0, crcErrors_ = 0, unknownDataType_ = 0;
    std::string lastError_;
};

}  // namespace livgm::drivers::livox
