// SPDX-License-Identifier: MIT
#include "status_word.hpp"

namespace livgm::drivers::livox {

StatusWord StatusWord::decode(uint32_t w) {
    StatusWord s;
    s.temperature = w & 0x3;
    s.voltage = (w >> 2) & 0x3;
    s.motor = (w >> 4) & 0x3;
    s.dirty = (w >> 6) & 0x3;
    s.firmwareError = (w >> 8) & 1;
    s.ppsOk = (w >> 9) & 1;
    s.endOfLife = (w >> 10) & 1;
    s.fanWarning = (w >> 11) & 1;
    s.selfHeating = (w >> 12) & 1;
    s.ptpOk = (w >> 13) & 1;
    s.timeSync = static_cast<TimeSyncSource>((w >> 14) & 0x7);
    s.system = (w >> 30) & 0x3;
    return s;
}

uint32_t StatusWord::encode() const {
    return static_cast<uint32_t>(temperature & 3) | static_cast<uint32_t>(voltage & 3) << 2 |
           static_cast<uint32_t>(motor & 3) << 4 | static_cast<uint32_t>(dirty & 3) << 6 |
           static_cast<uint32_t>(firmwareError) << 8 | static_cast<uint32_t>(ppsOk) << 9 |
           static_cast<uint32_t>(endOfLife) << 10 | static_cast<uint32_t>(fanWarning) << 11 |
           static_cast<uint32_t>(selfHeating) << 12 | static_cast<uint32_t>(ptpOk) << 13 |
           (static_cast<uint32_t>(timeSync) & 7) << 14 | static_cast<uint32_t>(system & 3) << 30;
}

}  // namespace livgm::drivers::livox
