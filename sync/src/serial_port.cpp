// SPDX-License-Identifier: MIT
#include "livgm/sync/serial_port.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace livgm::sync {
namespace {

speed_t speedOf(unsigned baud) {
    switch (baud) {
        case 4800: return B4800;
        case 9600: return B9600;
        case 19200: return B19200;
        case 38400: return B38400;
        case 57600: return B57600;
        case 115200: return B115200;
        default: return 0;
    }
}

}  // namespace

core::Result<SerialPort> SerialPort::open(const SerialSettings& settings) {
    const speed_t speed = speedOf(settings.baud);
    if (speed == 0) {
        return core::Status(core::StatusCode::InvalidInput,
                            "gprmc: baud " + std::to_string(settings.baud) +
                                " is not one of 4800, 9600, 19200, 38400, 57600, 115200 (the Avia wants 9600)");
    }
    const int fd = ::open(settings.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        return core::Status(core::StatusCode::Unavailable,
                            "gprmc: cannot open " + settings.path + ": " + std::strerror(errno) +
                                " (is the USB-serial adapter plugged in, and is the user in the dialout group?)");
    }
    termios tio{};
    if (tcgetattr(fd, &tio) != 0) {
        const std::string reason = std::strerror(errno);
        ::close(fd);
        return core::Status(core::StatusCode::InvalidInput, "gprmc: " + settings.path + " is not a serial port: " + reason);
    }
    cfmakeraw(&tio);
    tio.c_cflag &= ~(PARENB | CSTOPB | CSIZE | CRTSCTS);
    tio.c_cflag |= CS8 | CLOCAL | CREAD;  // 8N1, no modem lines, no flow control
    cfsetispeed(&tio, speed);
    cfsetospeed(&tio, speed);
    if (tcsetattr(fd, TCSANOW, &tio) != 0) {
        const std::string reason = std::strerror(errno);
        ::close(fd);
        return core::Status(core::StatusCode::IoError, "gprmc: setting " + settings.path + " to 8N1: " + reason);
    }
    return SerialPort(fd, settings.path);
}

SerialPort::SerialPort(SerialPort&& other) noexcept : fd_(other.fd_), path_(std::move(other.path_)) { other.fd_ = -1; }

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
    if (this != &other) {
        if (fd_ >= 0) ::close(fd_);
        fd_ = other.fd_, path_ = std::move(other.path_);
        other.fd_ = -1;
    }
    return *this;
}

SerialPort::~SerialPort() {
    if (fd_ >= 0) ::close(fd_);
}

core::Status SerialPort::write(const std::string& text) {
    const ssize_t n = ::write(fd_, text.data(), text.size());
    if (n == static_cast<ssize_t>(text.size())) return core::Status::ok();
    if (n < 0) return core::Status(core::StatusCode::IoError, "gprmc: writing " + path_ + ": " + std::strerror(errno));
    return core::Status(core::StatusCode::IoError, "gprmc: " + path_ + " took " + std::to_string(n) + " of " +
                                                       std::to_string(text.size()) + " bytes (its buffer is full)");
}

}  // namespace livgm::sync
