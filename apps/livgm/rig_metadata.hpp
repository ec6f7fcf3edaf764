// SPDX-License-Identifier: MIT
// The MCAP Metadata records every log file carries (DESIGN.md §6): the rig description as it
// was, its calibration in plain numbers, and the software that wrote the file. A researcher
// who finds one split file a month later can still tell what made it.
#pragma once

#include <string>
#include <vector>

#include "livgm/core/rig_description.hpp"
#include "livgm/recorder/mcap_records.hpp"

namespace livgm::apps {

std::vector<recorder::MetadataRecord> rigMetadata(const core::RigDescription& rig,
                                                  const std::string& rigYamlText);

}  // namespace livgm::apps
