// SPDX-License-Identifier: MIT
#include "livox_crc.hpp"

#include <zlib.h>

namespace livgm::drivers::livox {

uint16_t crc16(std::span<const uint8_t> bytes) {
    uint16_t crc = 0x4C49;
    for (const uint8_t b : bytes) {
        crc ^= b;
        for (int bit = 0; bit < 8; ++bit) crc = (crc & 1) ? (crc >> 1) ^ 0x8408 : crc >> 1;
    }
    return crc;
}

uint32_t crc32(std::span<const uint8_t> bytes) {
    // zlib's crc32() takes the previous CRC value and handles the pre/post inversion itself,
    // so continuing from the seed is exactly the vendor's computation.
    return static_cast<uint32_t>(::crc32(0x564F580Au, bytes.data(), static_cast<uInt>(bytes.size())));
}

}  // namespace livgm::drivers::livox
