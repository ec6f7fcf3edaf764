// SPDX-License-Identifier: MIT
// CRC-32 (IEEE, as zlib computes it) is the one MCAP uses for chunks, Data End and the summary.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <span>

namespace livgm::recorder {

inline uint32_t crc32Update(uint32_t crc, std::span<const uint8_t> bytes) {
    // zlib takes a uInt length; feed huge spans in pieces.
    while (!bytes.empty()) {
        const size_t n = std::min<size_t>(bytes.size(), 1u << 30);
        crc = static_cast<uint32_t>(::crc32(crc, bytes.data(), static_cast<uInt>(n)));
        bytes = bytes.subspan(n);
    }
    return crc;
}

}  // namespace livgm::recorder
