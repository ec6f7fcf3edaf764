// SPDX-License-Identifier: MIT
// Quantities as users type them on the command line: durations ("10s", "250ms", "2m", "1h", or
// bare seconds) and sizes ("500MB", "2GB", "64KiB", or bare bytes).
#pragma once

#include <cstdint>
#include <string>

#include "livgm/core/stamp.hpp"
#include "livgm/core/status.hpp"

namespace livgm::core {

Result<Duration> parseDuration(const std::string& text);
Result<uint64_t> parseByteSize(const std::string& text);

}  // namespace livgm::core
