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

// Appends `data`, compressed, to `out`: straight into the chunk being built, so the compressed
// bytes are not copied once more (at the rig's rate every copy costs a few per cent of a core).
core::Status compressAppend(Compression compression, std::span<const uint8_t> data, int zstdLevel,
                            std::vector<uint8_t>& out);

// `name` as stored in the Chunk record; the output must be exactly `uncompressedSize` bytes.
core::Result<std::vector<uint8_t>> decompress(const std::string& name,
                                              std::span<const uint8_t> data,
                                              uint64_t uncompressedSize);

}  // namespace livgm::recorder
