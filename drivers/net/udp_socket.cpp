// SPDX-License-Identifier: MIT
#include "udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <ifaddrs.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace livgm::drivers::net {

using core::Result;
using core::Status;
using core::StatusCode;

namespace {

sockaddr_in toSockaddr(const Endpoint& e) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(e.address);
    a.sin_port = htons(e.port);
    return a;
}

}  // namespace

std::string Endpoint::toString() const { return formatIpv4(address) + ":" + std::to_string(port); }

std::optional<uint32_t> parseIpv4(const std::string& text) {
    in_addr a{};
    if (inet_pton(AF_INET, text.c_str(), &a) != 1) return std::nullopt;
    return ntohl(a.s_addr);
}

std::string formatIpv4(uint32_t address) {
    in_addr a{htonl(address)};
    char text[INET_ADDRSTRLEN];
    inet_ntop(AF_INET, &a, text, sizeof(text));
    return text;
}

bool isLoopback(uint32_t address) { return (address >> 24) == 127; }

std::optional<uint32_t> localAddressFacing(uint32_t peer) {
    ifaddrs* list = nullptr;
    if (getifaddrs(&list) != 0) return std::nullopt;
    std::optional<uint32_t> found;
    for (ifaddrs* i = list; i && !found; i = i->ifa_next) {
        if (!i->ifa_addr || !i->ifa_netmask || i->ifa_addr->sa_family != AF_INET) continue;
        const uint32_t addr = ntohl(reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr.s_addr);
        const uint32_t mask = ntohl(reinterpret_cast<sockaddr_in*>(i->ifa_netmask)->sin_addr.s_addr);
        if ((addr & mask) == (peer & mask)) found = addr;
    }
    freeifaddrs(list);
    return found;
}

UdpSocket::~UdpSocket() { close(); }

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
    if (this != &other) {
        close();
        fd_ = other.fd_;
        other.fd_ = -1;
    }
    return *this;
}

void UdpSocket::close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

Result<UdpSocket> UdpSocket::bind(const Endpoint& local, bool reuse) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) return Status(StatusCode::IoError, std::string("cannot create a UDP socket: ") + std::strerror(errno));
    UdpSocket socket(fd);
    const int on = 1;
    if (reuse) setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof(on));
    // A full-rate Avia sends ~3.4 MB/s; a deep receive buffer rides out scheduling hiccups.
    const int buffer = 8 << 20;
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof(buffer));
    // The kernel's receive time (CLOCK_REALTIME, rig time) with each datagram; receive() falls
    // back to the clock read when a kernel gives none.
    setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on));
    const sockaddr_in a = toSockaddr(local);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
        const int e = errno;
        return Status(StatusCode::IoError,
                      "cannot bind UDP " + local.toString() + ": " + std::strerror(e) +
                          (e == EADDRINUSE ? " (another program, or another livgm, is using the port)"
                           : e == EADDRNOTAVAIL ? " (no interface of this machine has that address)"
                                                 : ""));
    }
    return socket;
}

Status UdpSocket::sendTo(const Endpoint& to, std::span<const uint8_t> bytes) const {
    const sockaddr_in a = toSockaddr(to);
    const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof(a));
    if (n < 0) return Status(StatusCode::IoError, "send to " + to.toString() + " failed: " + std::strerror(errno));
    return Status::ok();
}

std::optional<size_t> UdpSocket::receive(std::span<uint8_t> buffer, Endpoint& from, core::Stamp* arrival) const {
    sockaddr_in a{};
    iovec data{buffer.data(), buffer.size()};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
    msghdr message{};
    message.msg_name = &a;
    message.msg_namelen = sizeof(a);
    message.msg_iov = &data;
    message.msg_iovlen = 1;
    message.msg_control = control;
    message.msg_controllen = sizeof(control);
    const ssize_t n = ::recvmsg(fd_, &message, MSG_TRUNC);
    if (n < 0) return std::nullopt;
    from = {ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
    if (arrival) {
        *arrival = core::rigNow();
        for (cmsghdr* c = CMSG_FIRSTHDR(&message); c; c = CMSG_NXTHDR(&message, c)) {
            if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
            timespec t;
            std::memcpy(&t, CMSG_DATA(c), sizeof t);
            *arrival = core::Stamp::fromNanoseconds(int64_t{t.tv_sec} * 1'000'000'000 + t.tv_nsec);
        }
    }
    return static_cast<size_t>(n);  // with MSG_TRUNC: the real size, even if it did not fit
}

Endpoint UdpSocket::local() const {
    sockaddr_in a{};
    socklen_t length = sizeof(a);
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &length);
    return {ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
}

}  // namespace livgm::drivers::net
