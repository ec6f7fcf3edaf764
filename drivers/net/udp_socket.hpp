// SPDX-License-Identifier: MIT
// UdpSocket: a non-blocking IPv4 UDP socket that owns its descriptor.
#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "livgm/core/stamp.hpp"
#include "livgm/core/status.hpp"

namespace livgm::drivers::net {

struct Endpoint {
    uint32_t address = 0;  // host byte order
    uint16_t port = 0;
    bool operator==(const Endpoint&) const = default;
    std::string toString() const;
};

std::optional<uint32_t> parseIpv4(const std::string& text);
std::string formatIpv4(uint32_t address);
bool isLoopback(uint32_t address);

// The address of a local interface in the same subnet as `peer`, as the vendor SDK picks it.
std::optional<uint32_t> localAddressFacing(uint32_t peer);

class UdpSocket {
public:
    UdpSocket() = default;
    ~UdpSocket();
    UdpSocket(UdpSocket&& other) noexcept;
    UdpSocket& operator=(UdpSocket&& other) noexcept;

    // Port 0 lets the kernel choose; `reuse` sets SO_REUSEADDR for well-known ports.
    static core::Result<UdpSocket> bind(const Endpoint& local, bool reuse = false);

    core::Status sendTo(const Endpoint& to, std::span<const uint8_t> bytes) const;
    // One datagram into `buffer`; empty when none is waiting. `from` gets the sender and
    // `arrival`, when given, the rig time the kernel received it (SO_TIMESTAMPNS): a datagram
    // that waited in the socket while the reader was busy keeps the time it came.
    std::optional<size_t> receive(std::span<uint8_t> buffer, Endpoint& from, core::Stamp* arrival = nullptr) const;
    Endpoint local() const;
    int fd() const { return fd_; }
    bool isOpen() const { return fd_ >= 0; }
    void close();

private:
    explicit UdpSocket(int fd) : fd_(fd) {}
    int fd_ = -1;
};

}  // namespace livgm::drivers::net
