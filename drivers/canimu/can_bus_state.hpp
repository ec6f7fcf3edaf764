// SPDX-License-Identifier: MIT
// CanBusState: what the controller's error frames (linux/can/error.h) say about the bus: its
// error state (active, warning, passive, bus-off), restarts and buffer overflows.
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <string>

namespace livgm::drivers::canimu {

// The error classes a driver asks the kernel for (CAN_RAW_ERR_FILTER).
can_err_mask_t watchedErrorClasses();

class CanBusState {
  public:
    // One error frame (CAN_ERR_FLAG set). Returns a line worth logging when the state changed.
    std::string onErrorFrame(const can_frame& frame);
    // A data frame arrived: a bus that delivers is not off (the controller restarted unseen).
    void onDataFrame();

    const char* state() const;  // error-active | error-warning | error-passive | bus-off
    bool busOff() const { return level_ == Level::BusOff; }
    uint64_t errorFrames() const { return errorFrames_; }
    uint64_t busOffs() const { return busOffs_; }
    uint64_t restarts() const { return restarts_; }
    uint64_t overflows() const { return overflows_; }

  private:
    enum class Level { Active, Warning, Passive, BusOff };
    Level level_ = Level::Active;
    uint64_t errorFrames_ = 0, busOffs_ = 0, restarts_ = 0, overflows_ = 0;
};

}  // namespace livgm::drivers::canimu
