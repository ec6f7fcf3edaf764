// SPDX-License-Identifier: MIT
#include "livgm/sync/ptp_monitor.hpp"

#include "livgm/core/command_output.hpp"

#include <cmath>
#include <cctype>
#include <cstdio>
#include <sstream>

namespace livgm::sync {
namespace {

// pmc prints the values as "key   value"; offsets are decimal nanoseconds ("-14.0").
bool valueOf(const std::string& line, const std::string& key, std::string& value) {
    std::istringstream in(line);
    std::string k;
    if (!(in >> k) || k != key) return false;
    return static_cast<bool>(in >> value);
}

int64_t nanoseconds(const std::string& text) {
    try {
        return std::llround(std::stod(text));
    } catch (...) {
        return 0;
    }
}

}  // namespace

PtpState parsePmcOutput(const std::string& text, int64_t offsetLimitNs) {
    PtpState state;
    std::istringstream in(text);
    std::string line, value;
    bool portData = false, timeStatus = false, currentData = false;
    while (std::getline(in, line)) {
        if (line.find("RESPONSE MANAGEMENT PORT_DATA_SET") != std::string::npos) portData = true;
        if (line.find("RESPONSE MANAGEMENT TIME_STATUS_NP") != std::string::npos) timeStatus = true;
        if (line.find("RESPONSE MANAGEMENT CURRENT_DATA_SET") != std::string::npos) currentData = true;
        if (valueOf(line, "portState", value)) state.portState = value;
        if (valueOf(line, "gmPresent", value)) state.masterPresent = value == "true";
        if (valueOf(line, "gmIdentity", value)) state.grandmaster = value;
        if (valueOf(line, "offsetFromMaster", value)) state.offsetNs = nanoseconds(value);
        if (valueOf(line, "meanPathDelay", value)) state.pathDelayNs = nanoseconds(value);
        if (valueOf(line, "stepsRemoved", value)) state.stepsRemoved = static_cast<uint32_t>(nanoseconds(value));
    }
    state.reachable = portData || timeStatus || currentData;
    if (!state.reachable) {
        state.problem = "ptp4l does not answer on its management socket (is it running? check `systemctl status ptp4l`)";
    } else if (state.portState == "FAULTY" || state.portState == "DISABLED") {
        state.problem = "the PTP port is " + state.portState + " (link down, or no timestamping on the interface)";
    } else if (!state.masterPresent || state.portState == "LISTENING") {
        // A slave that lost its master falls back to LISTENING (gmPresent may still say true).
        state.problem = "no PTP master: none heard, or the grandmaster was lost (port " + state.portState + ")";
    } else if ((state.portState == "SLAVE" || state.portState == "UNCALIBRATED") &&
               std::llabs(state.offsetNs) > offsetLimitNs) {
        state.problem = "the PTP slave is " + std::to_string(state.offsetNs / 1000) + " us off its master (limit " +
                        std::to_string(offsetLimitNs / 1000) + " us)";
    }
    return state;
}

core::Status PtpMonitor::validate(const PtpMonitorSpec& spec) {
    // The path goes through a shell: keep it to characters a path needs.
    for (char c : spec.udsPath + spec.pmc) {
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '/' || c == '.' || c == '_' || c == '-')) {
            return core::Status(core::StatusCode::InvalidInput,
                                "ptp: '" + spec.udsPath + "' / '" + spec.pmc + "': use letters, digits and / . _ - only");
        }
    }
    return core::Status::ok();
}

PtpState PtpMonitor::poll() const {
    const std::string command = "timeout 2 " + spec_.pmc + " -u -b 0 -s " + spec_.udsPath +
                                " 'GET PORT_DATA_SET' 'GET TIME_STATUS_NP' 'GET CURRENT_DATA_SET' 2>&1";
    return parsePmcOutput(core::commandOutput(command), spec_.offsetLimitNs);
}

}  // namespace livgm::sync
