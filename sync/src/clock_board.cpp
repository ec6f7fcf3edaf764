// SPDX-License-Identifier: MIT
#include "livgm/sync/clock_board.hpp"

namespace livgm::sync {

std::shared_ptr<core::ClockModel> ClockBoard::clockFor(const std::string& name) {
    std::lock_guard lock(mutex_);
    auto& clock = clocks_[name];
    if (!clock) clock = std::make_shared<MinDelayClock>();
    return clock;
}

std::vector<core::ClockState> ClockBoard::states() const {
    std::lock_guard lock(mutex_);
    std::vector<core::ClockState> out;
    for (const auto& [name, clock] : clocks_) {
        const auto e = clock->estimate();
        out.push_back({name, e.valid, e.offsetNs, e.referenceDeviceNs, e.driftPpm, e.uncertaintyNs, e.pairs,
                       e.outliers, e.resets});
    }
    return out;
}

}  // namespace livgm::sync
