// SPDX-License-Identifier: MIT
// DiscoveryListener: the one socket on the discovery port (55000) that every Avia of this
// process shares. Two sockets on one UDP port would split the broadcasts between them, so the
// listener hands each broadcast to every registered driver instead.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "../net/udp_socket.hpp"
#include "commands.hpp"

namespace livgm::drivers::livox {

// Thread-safe. Callbacks run on the listener's thread and must only hand the broadcast over.
class DiscoveryListener {
public:
    using OnBroadcast = std::function<void(const Broadcast&, const net::Endpoint& from)>;

    // The process-wide listener of `port`, created on first use.
    static core::Result<std::shared_ptr<DiscoveryListener>> forPort(uint16_t port);
    ~DiscoveryListener();

    int subscribe(OnBroadcast callback);
    void unsubscribe(int id);
    uint64_t malformed() const;

private:
    explicit DiscoveryListener(net::UdpSocket socket);
    void run();

    net::UdpSocket socket_;
    std::thread thread_;
    mutable std::mutex mutex_;
    std::map<int, OnBroadcast> subscribers_;
    int nextId_ = 1;
    uint64_t malformed_ = 0;
    bool stop_ = false;
};

}  // namespace livgm::drivers::livox
