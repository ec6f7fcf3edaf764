// SPDX-License-Identifier: MIT
// CommandChannel: sends commands to one device and matches its ACKs by sequence number and
// command set/id, with a timeout and bounded retries per command (livox-sdk1-protocol.md §3).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "../net/udp_socket.hpp"
#include "control_frame.hpp"

namespace livgm::drivers::livox {

using Clock = std::chrono::steady_clock;

// Thread-bound: the driver's I/O thread calls everything.
class CommandChannel {
public:
    // The ACK, or nothing when every try timed out.
    using Reply = std::function<void(const std::optional<ControlFrame>& ack)>;

    static constexpr auto kTimeout = std::chrono::milliseconds(500);
    static constexpr int kTries = 3;

    explicit CommandChannel(const net::UdpSocket& socket) : socket_(socket) {}

    // `type` is Command for everything but the handshake, which the vendor SDK sends as an Ack.
    void send(const net::Endpoint& to, uint8_t set, uint8_t id, std::vector<uint8_t> payload, Reply reply,
              FrameType type = FrameType::Command);

    // Hands an incoming ACK to its command. False when it matches nothing pending.
    bool onAck(const ControlFrame& ack);

    // Resends what timed out and gives up on what ran out of tries.
    void poll(Clock::time_point now);

    // Forgets every pending command without calling its reply (the device is gone).
    void clear() { pending_.clear(); }
    size_t pendingCount() const { return pending_.size(); }
    uint64_t timeouts() const { return timeouts_; }

private:
    struct Pending {
        net::Endpoint to;
        std::vector<uint8_t> bytes;
        uint8_t set, id;
        Reply reply;
        Clock::time_point deadline;
        int triesLeft;
    };
    uint16_t nextSequence();

    const net::UdpSocket& socket_;
    std::map<uint16_t, Pending> pending_;
    uint16_t sequence_ = 0;
    uint64_t timeouts_ = 0;
};

}  // namespace livgm::drivers::livox
