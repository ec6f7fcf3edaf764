// SPDX-License-Identifier: MIT
// PtpMonitor: the state of linuxptp's ptp4l, read through its management socket with pmc
// (`pmc -u -b 0 -s <uds> 'GET PORT_DATA_SET' 'GET TIME_STATUS_NP' 'GET CURRENT_DATA_SET'`), the
// tool linuxptp itself ships for this. On the rig ptp4l is the master on the LiDAR's port; the
// same reading serves a slave (its offset and path delay to the master).
#pragma once

#include <cstdint>
#include <string>

#include "livgm/core/status.hpp"

namespace livgm::sync {

struct PtpState {
    bool reachable = false;        // ptp4l answered
    std::string portState;         // INITIALIZING, LISTENING, MASTER, UNCALIBRATED, SLAVE, FAULTY, ...
    bool masterPresent = false;    // TIME_STATUS_NP gmPresent
    std::string grandmaster;       // gmIdentity
    int64_t offsetNs = 0;          // CURRENT_DATA_SET offsetFromMaster
    int64_t pathDelayNs = 0;       // CURRENT_DATA_SET meanPathDelay
    uint32_t stepsRemoved = 0;
    std::string problem;           // empty when all is well
};

// What pmc printed for the three GETs; `offsetLimitNs` is how far a slave may be off before
// it is reported out of sync.
PtpState parsePmcOutput(const std::string& text, int64_t offsetLimitNs);

struct PtpMonitorSpec {
    std::string udsPath = "/var/run/ptp4l";
    std::string pmc = "pmc";
    int64_t offsetLimitNs = 100'000;
};

class PtpMonitor {
  public:
    explicit PtpMonitor(PtpMonitorSpec spec) : spec_(std::move(spec)) {}
    // Runs pmc once (at most 2 s); an unreachable ptp4l is a state, not an error.
    PtpState poll() const;
    static core::Status validate(const PtpMonitorSpec& spec);

  private:
    PtpMonitorSpec spec_;
};

}  // namespace livgm::sync
