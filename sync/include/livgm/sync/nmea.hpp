// SPDX-License-Identifier: MIT
// The GPRMC sentence that tells the Avia which UTC second the last PPS edge began
// (camera-l515-can-sync.md §5). Livox's SDK parses the sentence by pattern and needs numbers in
// the latitude, longitude, speed and course fields to reach the date, so a host without a GPS
// sends zeros there, and a valid ("A") fix.
#pragma once

#include <cstdint>
#include <string>

namespace livgm::sync {

// "$GPRMC,hhmmss.00,A,0000.0000,N,00000.0000,E,0.0,0.0,ddmmyy,,,A*CS\r\n" for the UTC second
// that contains `rigNs`.
std::string gprmcSentence(int64_t rigNs);

// The two hex digits after '*': the XOR of every character between '$' and '*'.
uint8_t nmeaChecksum(const std::string& body);

}  // namespace livgm::sync
