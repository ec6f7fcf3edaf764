// SPDX-License-Identifier: MIT
// The 32-bit status word of every Avia data packet and heartbeat (livox-sdk1-protocol.md §7).
#pragma once

#include <cstdint>

namespace livgm::drivers::livox {

enum class TimeSyncSource : uint8_t { None = 0, Ptp = 1, Gps = 2, Pps = 3, Abnormal = 4 };

struct StatusWord {
    uint8_t temperature = 0;  // 0 normal, 1 high/low, 2 extremely high/low
    uint8_t voltage = 0;      // 0 normal, 1 high, 2 extremely high
    uint8_t motor = 0;        // 0 normal, 1 warning, 2 error
    uint8_t dirty = 0;        // 0 clean, 1 dirty or blocked
    bool firmwareError = false;
    bool ppsOk = false;
    bool endOfLife = false;
    bool fanWarning = false;
    bool selfHeating = false;
    bool ptpOk = false;
    TimeSyncSource timeSync = TimeSyncSource::None;
    uint8_t system = 0;  // 0 normal, 1 warning, 2 error

    static StatusWord decode(uint32_t word);
    uint32_t encode() const;
};

}  // namespace livgm::drivers::livox
