// SPDX-License-Identifier: MIT
// The libgpiod 1.6 chip. Compiled always; it runs only where /dev/gpiochip* exists (the rig).
#include "livgm/sync/gpio_chip.hpp"

#include <gpiod.h>
#include <sys/utsname.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

namespace livgm::sync {
namespace {

core::Status systemError(const std::string& what) {
    return core::Status(core::StatusCode::Unavailable, what + ": " + std::strerror(errno));
}

class LibgpiodOutput : public GpioOutputLine {
  public:
    explicit LibgpiodOutput(gpiod_line* line) : line_(line) {}
    ~LibgpiodOutput() override { gpiod_line_release(line_); }
    core::Status set(bool high) override {
        if (gpiod_line_set_value(line_, high ? 1 : 0) == 0) return core::Status::ok();
        return systemError("gpio: setting line " + std::to_string(gpiod_line_offset(line_)));
    }

  private:
    gpiod_line* line_;
};

class LibgpiodEvents : public GpioEventLine {
  public:
    explicit LibgpiodEvents(gpiod_line* line) : line_(line) {}
    ~LibgpiodEvents() override { gpiod_line_release(line_); }
    int fd() const override { return gpiod_line_event_get_fd(line_); }

  private:
    gpiod_line* line_;
};

class LibgpiodChip : public GpioChip {
  public:
    explicit LibgpiodChip(gpiod_chip* chip) : chip_(chip) {}
    ~LibgpiodChip() override { gpiod_chip_close(chip_); }
    std::string name() const override { return gpiod_chip_name(chip_); }
    unsigned lines() const override { return gpiod_chip_num_lines(chip_); }

    core::Result<std::unique_ptr<GpioOutputLine>> requestOutput(unsigned offset,
                                                                const std::string& consumer) override {
        auto line = lineAt(offset);
        if (!line.isOk()) return line.status();
        if (gpiod_line_request_output(line.value(), consumer.c_str(), 0) != 0) {
            return systemError(requestFailure(offset, "as an output"));
        }
        return std::unique_ptr<GpioOutputLine>(std::make_unique<LibgpiodOutput>(line.value()));
    }

    core::Result<std::unique_ptr<GpioEventLine>> requestEvents(unsigned offset, EdgeSelection edges,
                                                               const std::string& consumer) override {
        auto line = lineAt(offset);
        if (!line.isOk()) return line.status();
        const int rc = edges == EdgeSelection::Rising    ? gpiod_line_request_rising_edge_events(line.value(), consumer.c_str())
                       : edges == EdgeSelection::Falling ? gpiod_line_request_falling_edge_events(line.value(), consumer.c_str())
                                                         : gpiod_line_request_both_edges_events(line.value(), consumer.c_str());
        if (rc != 0) return systemError(requestFailure(offset, "for edge events"));
        return std::unique_ptr<GpioEventLine>(std::make_unique<LibgpiodEvents>(line.value()));
    }

  private:
    core::Result<gpiod_line*> lineAt(unsigned offset) {
        if (offset >= lines()) {
            return core::Status(core::StatusCode::InvalidInput,
                                "gpio: " + name() + " has lines 0 to " + std::to_string(lines() - 1) +
                                    ", not " + std::to_string(offset) + " (gpioinfo " + name() + " lists them)");
        }
        gpiod_line* line = gpiod_chip_get_line(chip_, offset);
        if (!line) return systemError("gpio: line " + std::to_string(offset) + " of " + name());
        return line;
    }
    std::string requestFailure(unsigned offset, const char* how) const {
        // EBUSY: another consumer holds it (gpioinfo shows which).
        return "gpio: requesting line " + std::to_string(offset) + " of " + name() + " " + how;
    }

    gpiod_chip* chip_;
};

}  // namespace

const char* toString(Edge edge) { return edge == Edge::Rising ? "rising" : "falling"; }

core::Result<std::unique_ptr<GpioChip>> openGpioChip(const std::string& device) {
    gpiod_chip* chip = gpiod_chip_open_lookup(device.c_str());
    if (!chip) {
        return core::Status(core::StatusCode::Unavailable,
                            "gpio: cannot open chip '" + device + "': " + std::strerror(errno) +
                                " (gpiodetect lists the chips; the user needs the gpio group of udev/)");
    }
    return std::unique_ptr<GpioChip>(std::make_unique<LibgpiodChip>(chip));
}

core::Result<std::vector<LineEvent>> readLineEvents(int fd) {
    gpiod_line_event events[16];
    const int n = gpiod_line_event_read_fd_multiple(fd, events, 16);
    if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) return std::vector<LineEvent>{};
        return systemError("gpio: reading line events");
    }
    std::vector<LineEvent> out;
    out.reserve(n);
    for (int i = 0; i < n; ++i) {
        out.push_back({events[i].event_type == GPIOD_LINE_EVENT_RISING_EDGE ? Edge::Rising : Edge::Falling,
                       static_cast<int64_t>(events[i].ts.tv_sec) * 1'000'000'000 + events[i].ts.tv_nsec});
    }
    return out;
}

int gpioEventClock() {
    utsname u{};
    int major = 0, minor = 0;
    if (uname(&u) == 0 && std::sscanf(u.release, "%d.%d", &major, &minor) == 2) {
        if (major < 5 || (major == 5 && minor < 7)) return CLOCK_REALTIME;
    }
    return CLOCK_MONOTONIC;
}

}  // namespace livgm::sync
