// SPDX-License-Identifier: MIT
// Durations as users type them on the command line: "10s", "250ms", "2m", "1h", or bare seconds.
#pragma once

#include <string>

#include "livgm/core/stamp.hpp"
#include "livgm/core/status.hpp"

namespace livgm::core {

Result<Duration> parseDuration(const std::string& text);

}  // namespace livgm::core
