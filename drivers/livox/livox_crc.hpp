// SPDX-License-Identifier: MIT
// The two checksums of Livox SDK 1 frames (shared/notes/livox-sdk1-protocol.md §2).
#pragma once

#include <cstdint>
#include <span>

namespace livgm::drivers::livox {

// CRC-16/MCRF4XX (reflected 0x1021) seeded with 0x4C49 ("LI"), over the 7 header bytes.
uint16_t crc16(std::span<const uint8_t> bytes);

// CRC-32 (IEEE, reflected) continued from 0x564F580A ("VOX\n"), over the frame minus its CRC.
uint32_t crc32(std::span<const uint8_t> bytes);

}  // namespace livgm::drivers::livox
