// SPDX-License-Identifier: MIT
#include "discovery_listener.hpp"

#include <poll.h>

#include <array>

#include "control_frame.hpp"

namespace livgm::drivers::livox {

core::Result<std::shared_ptr<DiscoveryListener>> DiscoveryListener::forPort(uint16_t port) {
    static std::mutex mutex;
    static std::map<uint16_t, std::weak_ptr<DiscoveryListener>> listeners;
    std::lock_guard lock(mutex);
    if (auto existing = listeners[port].lock()) return existing;
    // No SO_REUSEADDR: a second listener (another livgm, the vendor driver) would silently take
    // half the broadcasts, so it must fail loudly instead.
    auto socket = net::UdpSocket::bind({0, port});
    if (!socket.isOk()) return socket.status();
    std::shared_ptr<DiscoveryListener> listener(new DiscoveryListener(std::move(socket).value()));
    listeners[port] = listener;
    return listener;
}

DiscoveryListener::DiscoveryListener(net::UdpSocket socket) : socket_(std::move(socket)) {
    thread_ = std::thread([this] { run(); });
}

DiscoveryListener::~DiscoveryListener() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    thread_.join();
}

int DiscoveryListener::subscribe(OnBroadcast callback) {
    std::lock_guard lock(mutex_);
    subscribers_[nextId_] = std::move(callback);
    return nextId_++;
}

void DiscoveryListener::unsubscribe(int id) {
    std::lock_guard lock(mutex_);
    subscribers_.erase(id);
}

uint64_t DiscoveryListener::malformed() const {
    std::lock_guard lock(mutex_);
    return malformed_;
}

void DiscoveryListener::run() {
    std::array<uint8_t, 2048> buffer;
    while (true) {
        {
            std::lock_guard lock(mutex_);
            if (stop_) return;
        }
        pollfd p{socket_.fd(), POLLIN, 0};
        if (::poll(&p, 1, 50) <= 0) continue;
        net::Endpoint from;
        while (auto n = socket_.receive(buffer, from)) {
            ControlFrame frame;
            const bool fits = *n <= buffer.size();
            const auto error = fits ? parseFrame(std::span(buffer).first(*n), frame) : FrameError::BadLength;
            std::optional<Broadcast> broadcast;
            if (error == FrameError::None && frame.type == FrameType::Message && frame.commandSet == 0 &&
                frame.commandId == general::kBroadcast) {
                broadcast = decodeBroadcast(frame.payload);
            }
            std::lock_guard lock(mutex_);
            if (!broadcast) {
                ++malformed_;
                continue;
            }
            for (auto& [id, callback] : subscribers_) callback(*broadcast, from);
        }
    }
}

}  // namespace livgm::drivers::livox
