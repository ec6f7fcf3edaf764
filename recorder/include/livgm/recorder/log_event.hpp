// SPDX-License-Identifier: MIT
// Something that happened at a time in a log (a device lost, a PTP master gone), as
// `livgm log info` lists it.
#pragma once

#include <cstdint>
#include <string>

namespace livgm::recorder {

struct LogEvent {
    int64_t stampNs;
    std::string what;
};

}  // namespace livgm::recorder
