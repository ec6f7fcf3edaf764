// SPDX-License-Identifier: MIT
// CRC-32 (IEEE, as zlib computes it) is the one MCAP uses for chunks, Data End and the summary.
#pragma once

#include <cstdint>
#include <span>

namespace livgm::recorder {

// zlib's crc32(crc, bytes): start from 0, and feed the result back in to continue. On an x86-64
// with carry-less multiplication it folds 64 bytes at a time, several times faster than zlib's
// tables (each byte of a recording goes through it twice, at hundreds of MB/s).
uint32_t crc32Update(uint32_t crc, std::span<const uint8_t> bytes);

}  // namespace livgm::recorder
