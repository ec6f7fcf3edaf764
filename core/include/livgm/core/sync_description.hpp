// SPDX-License-Identifier: MIT
// The rig file's `sync:` section: which GPIO lines the sync service drives and watches, the
// GPRMC port, PTP supervision (sync/, `livgm syncd`, and `livgm record` in-process).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace livgm::core {

class ConfigMap;

struct SyncDescription {
    bool enabled = false;
    // A libgpiod chip (/dev/gpiochip0, gpiochip0, its label or number), or "fake": a chip with
    // `fake_lines` lines that exists only in this process (the simulated rig, a build machine).
    std::string gpioChip;
    unsigned fakeLines = 32;
    struct Output {
        bool enabled = false;
        unsigned line = 0;
        unsigned rateHz = 10;
        int64_t widthNs = 1'000'000;
    };
    Output cameraTrigger;  // `camera_trigger: {line, rate_hz: 10|20|30, width_us: 1000}`
    Output pps;            // `pps: {line, width_ms: 100}`, 1 Hz
    struct Gprmc {
        bool enabled = false;
        std::string port;  // a tty: /dev/ttyUSB0, /dev/ttyS1
        unsigned baud = 9600;
        int64_t delayNs = 50'000'000;  // after the PPS edge
    } gprmc;
    struct Capture {
        std::string name;
        unsigned line = 0;
        std::string edges = "rising";  // rising | falling | both
        // With the fake chip: the output line jumpered to this input.
        std::optional<unsigned> fakeSource;
    };
    std::vector<Capture> captures;
    struct Ptp {
        bool enabled = false;
        std::string uds = "/var/run/ptp4l";
        std::string pmc = "pmc";
        int64_t offsetLimitNs = 100'000;
    } ptp;
    // With the fake chip only: faults put into the camera trigger's edge records before the
    // matcher and /sync/trigger see them (`fake_faults:`), to show on the simulated rig that
    // every frame still gets its own edge. Fractions of the edges.
    struct FakeFaults {
        double lostEdges = 0;        // the record never arrives (its sequence is skipped)
        double duplicatedEdges = 0;  // a second record 30 us later (a bouncing line)
        double spuriousEdges = 0;    // an extra record between two edges (noise on the line)
        uint64_t seed = 1;
    } fakeFaults;
    int realtimePriority = 80;  // SCHED_FIFO priority of the edge generator; 0: normal priority
    // `cpu`: a CPU for the edge generator alone: it keeps to it, and the threads the process
    // starts after the service is created keep off it (-1: anywhere). A disk flush or a
    // compression burst on the same core is what makes an edge late by hundreds of µs.
    int cpu = -1;
    int64_t spinNs = 500'000;   // `spin_us`: the generator polls the clock this long before an edge
};

// Throws ConfigError (inside config parsing only) for a wrong key, line or rate.
SyncDescription readSyncDescription(ConfigMap& map);

}  // namespace livgm::core
