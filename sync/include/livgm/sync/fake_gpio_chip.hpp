// SPDX-License-Identifier: MIT
// FakeGpioChip: a GPIO chip for machines whose kernel offers none (no gpio-sim, no gpio-mockup).
// It behaves as the kernel does where the sync service can tell: an event line is a descriptor
// that delivers `struct gpioevent_data` records (the v1 uAPI's), which libgpiod's own reader
// decodes, stamped in the kernel's event clock (CLOCK_MONOTONIC); a line requested twice is busy;
// an offset past the chip's lines is refused. Output lines record when they toggled, and an
// output can be wired to an input of the same chip, as a jumper on the rig's header would be.
#pragma once

#include <functional>
#include <map>
#include <mutex>
#include <set>

#include "livgm/sync/gpio_chip.hpp"

namespace livgm::sync {

struct Toggle {
    int64_t realtimeNs = 0;   // CLOCK_REALTIME when the line changed
    int64_t monotonicNs = 0;  // CLOCK_MONOTONIC at the same moment
    bool high = false;
};

class FakeGpioChip : public GpioChip, public std::enable_shared_from_this<FakeGpioChip> {
  public:
    FakeGpioChip(std::string name, unsigned lines) : name_(std::move(name)), lines_(lines) {}
    ~FakeGpioChip() override;

    std::string name() const override { return name_; }
    unsigned lines() const override { return lines_; }
    core::Result<std::unique_ptr<GpioOutputLine>> requestOutput(unsigned offset,
                                                                const std::string& consumer) override;
    core::Result<std::unique_ptr<GpioEventLine>> requestEvents(unsigned offset, EdgeSelection edges,
                                                               const std::string& consumer) override;

    // An edge on an input line as the kernel would report it. False when nobody watches the
    // line or the edge is not one it asked for (the kernel drops those too).
    bool inject(unsigned offset, Edge edge, int64_t monotonicNs);
    // Edges of output `from` arrive at input `to`.
    void wire(unsigned from, unsigned to);
    // Called on every toggle of an output, on the toggling thread.
    void onToggle(std::function<void(unsigned offset, const Toggle&)> listener);

    std::vector<Toggle> toggles(unsigned offset) const;

  private:
    friend class FakeOutputLine;
    friend class FakeEventLine;
    struct Watch {
        int writeFd = -1;
        EdgeSelection edges = EdgeSelection::Both;
    };
    core::Status claim(unsigned offset);  // under mutex_
    void toggled(unsigned offset, bool high);
    void release(unsigned offset);

    const std::string name_;
    const unsigned lines_;
    mutable std::mutex mutex_;
    std::set<unsigned> requested_;
    std::map<unsigned, Watch> watches_;
    std::map<unsigned, unsigned> wires_;
    std::map<unsigned, std::vector<Toggle>> toggles_;
    std::function<void(unsigned, const Toggle&)> listener_;
};

}  // namespace livgm::sync
