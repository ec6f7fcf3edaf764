// SPDX-License-Identifier: MIT
// SerialPort: a tty opened raw (termios) for the GPRMC sentences, 9600 8N1 by default. Writes
// never block the generator thread: the port is non-blocking, and a sentence the tty's buffer
// cannot take is dropped and counted (a cable pulled with flow control on, for instance).
#pragma once

#include <cstdint>
#include <string>

#include "livgm/core/status.hpp"

namespace livgm::sync {

struct SerialSettings {
    std::string path;
    unsigned baud = 9600;
};

class SerialPort {
  public:
    static core::Result<SerialPort> open(const SerialSettings& settings);
    SerialPort(SerialPort&& other) noexcept;
    SerialPort& operator=(SerialPort&& other) noexcept;
    ~SerialPort();

    // All of `text` or an error (nothing is half written unless the tty took only part).
    core::Status write(const std::string& text);
    const std::string& path() const { return path_; }

  private:
    SerialPort(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
    int fd_ = -1;
    std::string path_;
};

}  // namespace livgm::sync
