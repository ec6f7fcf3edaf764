// SPDX-License-Identifier: MIT
// Chunk compression: zstd frames and LZ4 frames (never raw LZ4 blocks; foxglove/mcap#689).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "livgm/core/status.hpp"
#include "livgm/recorder/mcap_records.hpp"

namespace livgm::recorder {

core::Result<std::vector<uint8_t>> compress(Compression compression, std::span<const uint8_t> data,
                                            int zstdLevel);

// `name` as stored in the Chunk record; the output must be exactly `uncompressedSize` bytes.
core::Result<std::vector<uint8_t>> decompress(const std::string& name,
                                              std::span<const uint8_t> data,
                                              uint64_t uncompressedSize);

}  // namespace livgm::recorder
