// SPDX-License-Identifier: MIT
#include "livgm/sync/nmea.hpp"

#include <cstdio>
#include <ctime>

namespace livgm::sync {

uint8_t nmeaChecksum(const std::string& body) {
    uint8_t sum = 0;
    for (char c : body) sum ^= static_cast<uint8_t>(c);
    return sum;
}

std::string gprmcSentence(int64_t rigNs) {
    const int64_t secondsSinceEpoch = rigNs >= 0 ? rigNs / 1'000'000'000 : (rigNs + 1) / 1'000'000'000 - 1;
    const time_t t = static_cast<time_t>(secondsSinceEpoch);
    tm utc{};
    gmtime_r(&t, &utc);
    char body[96];
    std::snprintf(body, sizeof body, "GPRMC,%02d%02d%02d.00,A,0000.0000,N,00000.0000,E,0.0,0.0,%02d%02d%02d,,,A",
                  utc.tm_hour, utc.tm_min, utc.tm_sec, utc.tm_mday, utc.tm_mon + 1, utc.tm_year % 100);
    char tail[8];
    std::snprintf(tail, sizeof tail, "*%02X\r\n", nmeaChecksum(body));
    return std::string("$") + body + tail;
}

}  // namespace livgm::sync
