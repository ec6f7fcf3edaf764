// SPDX-License-Identifier: MIT
// One /sync/status as a person reads it (livgm syncd's lines, systemd's STATUS=) and as a
// program does (--json: one object per line).
#pragma once

#include <string>

#include "livgm/core/messages.hpp"

namespace livgm::apps {

std::string syncStatusLine(const core::SyncStatus& status);
std::string syncStatusJson(const core::SyncStatus& status);

}  // namespace livgm::apps
