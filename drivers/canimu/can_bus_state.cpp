// SPDX-License-Identifier: MIT
#include "can_bus_state.hpp"

#include <linux/can/error.h>

namespace livgm::drivers::canimu {

can_err_mask_t watchedErrorClasses() {
    // Bus-off and restarts change whether frames can arrive at all; controller errors carry
    // the warning and passive levels and the overflows (shared/notes/camera-l515-can-sync.md §4).
    return CAN_ERR_BUSOFF | CAN_ERR_RESTARTED | CAN_ERR_CRTL;
}

const char* CanBusState::state() const {
    switch (level_) {
        case Level::Active: return "error-active";
        case Level::Warning: return "error-warning";
        case Level::Passive: return "error-passive";
        case Level::BusOff: return "bus-off";
    }
    return "unknown";
}

std::string CanBusState::onErrorFrame(const can_frame& f) {
    ++errorFrames_;
    const Level before = level_;
    const can_err_mask_t cls = f.can_id & CAN_ERR_MASK;
    if (cls & CAN_ERR_CRTL) {
        const uint8_t c = f.data[1];
        if (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) ++overflows_;
        if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) level_ = Level::Passive;
        else if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) level_ = Level::Warning;
        if (c & CAN_ERR_CRTL_ACTIVE) level_ = Level::Active;
    }
    if (cls & CAN_ERR_BUSOFF) {
        if (level_ != Level::BusOff) ++busOffs_;
        level_ = Level::BusOff;
    }
    if (cls & CAN_ERR_RESTARTED) {
        ++restarts_;
        level_ = Level::Active;
    }
    if (level_ == before) return {};
    if (level_ == Level::BusOff)
        return "bus-off: the controller stopped after too many errors (check termination and wiring; "
               "restart-ms or networkd's RestartSec= brings it back)";
    return std::string("bus ") + state();
}

void CanBusState::onDataFrame() {
    if (level_ == Level::BusOff) level_ = Level::Active;
}

}  // namespace livgm::drivers::canimu
