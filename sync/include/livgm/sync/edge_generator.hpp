// SPDX-License-Identifier: MIT
// EdgeGenerator: the host as the rig's sync board. One thread drives the camera trigger and the
// PPS on GPIO output lines and writes a GPRMC sentence after each PPS edge, sleeping with
// clock_nanosleep until each edge's absolute rig time (CLOCK_REALTIME, so a clock stepped by
// PTP or chrony moves the edges with it). It asks for SCHED_FIFO and says so when the system
// refuses (no CAP_SYS_NICE, no LimitRTPRIO). Every edge is read back from the clock right after
// the line was set, and that measured time, not the plan, is what it publishes.
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "livgm/core/messages.hpp"
#include "livgm/sync/gpio_chip.hpp"
#include "livgm/sync/pulse_train.hpp"
#include "livgm/sync/serial_port.hpp"

namespace livgm::sync {

struct GeneratorSpec {
    std::optional<PulseTrainSpec> cameraTrigger;
    std::optional<PulseTrainSpec> pps;  // rate 1 Hz
    std::optional<SerialSettings> gprmc;
    int64_t gprmcDelayNs = 50'000'000;  // after the PPS edge: the Avia wants it 20-200 ms after
    int realtimePriority = 80;          // SCHED_FIFO priority; 0: do not ask
    // A CPU the thread keeps to (-1: any). With the rest of the process kept off it
    // (keepOffCpu), nothing of ours competes with an edge there.
    int cpu = -1;
    // The thread wakes this much before an edge and polls the clock for the rest: a timer
    // wake-up is late by tens of microseconds, a poll of the clock by well under one.
    int64_t spinNs = 500'000;
};

struct GeneratorCounters {
    bool realtimePriority = false;
    int cpu = -1;  // the CPU the thread was pinned to; -1: none asked, or refused
    uint64_t triggerEdges = 0;  // rising edges
    uint64_t ppsEdges = 0;
    uint64_t nmeaSentences = 0;
    uint64_t nmeaFailures = 0;
    uint64_t missedEdges = 0;  // rising edges skipped because the thread woke after them
    int64_t lastLatenessNs = 0;
    int64_t maxLatenessNs = 0;
    std::string lastError;
};

// Keeps the calling thread, and every thread it starts from now on, off `cpu`, so that a thread
// pinned there has it to itself; an error when the process may run nowhere else.
core::Status keepOffCpu(int cpu);

class EdgeGenerator {
  public:
    using Publish = std::function<void(const core::TriggerEvent&)>;
    EdgeGenerator(GeneratorSpec spec, GpioChip& chip, Publish publish);
    ~EdgeGenerator();

    // Requests the lines and opens the serial port; any refusal is an error naming it.
    core::Status start();
    void stop();
    GeneratorCounters counters() const;

  private:
    struct Train {
        PulseTrain train;
        std::unique_ptr<GpioOutputLine> output;
        int64_t index = 0;  // of the next rising edge
        bool high = false;
        int64_t fallAt = 0;  // while high: the measured rise plus the width
        uint32_t risingSequence = 0, fallingSequence = 0;
    };
    void run();
    void fire(Train& train, int64_t plannedNs);
    void raisePriority();

    const GeneratorSpec spec_;
    GpioChip& chip_;
    const Publish publish_;
    std::vector<Train> trains_;  // [0] camera trigger if any, then the PPS
    std::optional<SerialPort> serial_;
    std::thread thread_;
    std::atomic<bool> stop_{false};
    mutable std::mutex mutex_;
    GeneratorCounters counters_;
};

}  // namespace livgm::sync
