// SPDX-License-Identifier: MIT
// ClockBoard: the rig's device clocks by name, each a MinDelayClock handed out once and shared
// by whoever stamps with it; the sync service publishes every board's estimates.
#pragma once

#include <map>
#include <mutex>

#include "livgm/core/clock_model.hpp"
#include "livgm/core/messages.hpp"
#include "livgm/sync/min_delay_clock.hpp"

namespace livgm::sync {

class ClockBoard : public core::ClockProvider {
  public:
    std::shared_ptr<core::ClockModel> clockFor(const std::string& name) override;
    std::vector<core::ClockState> states() const;

  private:
    mutable std::mutex mutex_;
    std::map<std::string, std::shared_ptr<MinDelayClock>> clocks_;
};

}  // namespace livgm::sync
