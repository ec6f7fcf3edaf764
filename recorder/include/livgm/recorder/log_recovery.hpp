// SPDX-License-Identifier: MIT
// Recovery of a log the recorder could not close (crash, kill -9, power cut, a cut copy):
// every message of every complete, CRC-valid chunk is rewritten into a new, indexed MCAP.
#pragma once

#include <cstdint>
#include <string>

#include "livgm/core/status.hpp"
#include "livgm/recorder/mcap_reader.hpp"

namespace livgm::recorder {

struct RecoveryReport {
    FileHealth inputHealth = FileHealth::Complete;
    std::string inputDetail;
    bool written = false;  // false when the input was intact: nothing to do
    uint64_t messages = 0;
    uint64_t chunks = 0;
    uint64_t lostBytes = 0;  // of the input, after the last readable record
};

struct RecoveryOptions {
    // Threads that compress the rewritten chunks while the scan goes on; 0 compresses on the
    // caller's thread (same bytes, no threads: what the fuzz target uses to stay fast).
    int compressionThreads = 2;
};

// Reads `input` and, unless it is complete, writes `output` (which must not exist).
core::Result<RecoveryReport> recoverLog(const std::string& input, const std::string& output,
                                        const RecoveryOptions& recovery = {});

}  // namespace livgm::recorder
