// A listening NOTIFY_SOCKET, as systemd provides one to a Type=notify service.
#pragma once

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>
#include <vector>

namespace livgm::recorder::testing {

class NotifySocket {
  public:
    explicit NotifySocket(const std::string& path) : path_(path) {
        ::unlink(path.c_str());
        fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
        sockaddr_un address{};
        address.sun_family = AF_UNIX;
        std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
        bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0;
    }
    ~NotifySocket() {
        ::close(fd_);
        ::unlink(path_.c_str());
    }
    bool bound() const { return bound_; }

    // Every datagram that arrives within `wait`.
    std::vector<std::string> receive(std::chrono::milliseconds wait) {
        std::vector<std::string> got;
        const auto end = std::chrono::steady_clock::now() + wait;
        timeval tv{0, 10'000};
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
        while (std::chrono::steady_clock::now() < end) {
            char buffer[4096];
            const ssize_t n = ::recv(fd_, buffer, sizeof(buffer), 0);
            if (n > 0) got.emplace_back(buffer, static_cast<size_t>(n));
        }
        return got;
    }

  private:
    std::string path_;
    int fd_ = -1;
    bool bound_ = false;
};

inline size_t countContaining(const std::vector<std::string>& messages, const std::string& what) {
    size_t n = 0;
    for (const auto& m : messages) n += m.find(what) != std::string::npos;
    return n;
}

}  // namespace livgm::recorder::testing
