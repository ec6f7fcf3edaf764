// SPDX-License-Identifier: MIT
// GpioChip: the GPIO lines the sync service drives and watches. The real chip is libgpiod 1.6
// (the kernel's v1 character-device uAPI); the fake (fake_gpio_chip.hpp) stands in where the
// kernel offers no GPIO, as on a build machine. Both hand out event lines as file descriptors
// that carry the kernel's own event records, so the one reader below, libgpiod's, serves both.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "livgm/core/status.hpp"

namespace livgm::sync {

enum class Edge : uint8_t { Rising = 1, Falling = 2 };
enum class EdgeSelection { Rising, Falling, Both };

const char* toString(Edge edge);

// One edge as the kernel reported it, in the kernel's event clock: CLOCK_MONOTONIC since Linux
// 5.7, CLOCK_REALTIME before (the v1 uAPI cannot choose; see gpioEventClock()).
struct LineEvent {
    Edge edge = Edge::Rising;
    int64_t kernelNs = 0;
};

class GpioOutputLine {
  public:
    virtual ~GpioOutputLine() = default;
    virtual core::Status set(bool high) = 0;
};

class GpioEventLine {
  public:
    virtual ~GpioEventLine() = default;
    // Readable when events wait; read them with readLineEvents().
    virtual int fd() const = 0;
};

class GpioChip {
  public:
    virtual ~GpioChip() = default;
    virtual std::string name() const = 0;
    virtual unsigned lines() const = 0;
    virtual core::Result<std::unique_ptr<GpioOutputLine>> requestOutput(unsigned offset,
                                                                        const std::string& consumer) = 0;
    virtual core::Result<std::unique_ptr<GpioEventLine>> requestEvents(unsigned offset, EdgeSelection edges,
                                                                      const std::string& consumer) = 0;
};

// A chip by path (/dev/gpiochip0), name (gpiochip0), label or number, through libgpiod.
core::Result<std::unique_ptr<GpioChip>> openGpioChip(const std::string& device);

// Every event waiting on an event line's descriptor (at most 16 per call, as the kernel hands
// them out), read by libgpiod's gpiod_line_event_read_fd_multiple. Empty when none waits on a
// non-blocking descriptor.
core::Result<std::vector<LineEvent>> readLineEvents(int fd);

// Which clock this kernel stamps v1 line events with: CLOCK_MONOTONIC from Linux 5.7.
int gpioEventClock();

}  // namespace livgm::sync
