// SPDX-License-Identifier: MIT
// ClockModel: one device clock mapped onto rig time (DESIGN.md §4). Drivers stamp through it;
// the sync module implements it and apps hand each driver the model of its clock, so every
// device time in the rig is mapped the same way and the sync service can publish how well.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "livgm/core/exposure_matcher.hpp"
#include "livgm/core/stamp.hpp"

namespace livgm::core {

// rig(d) = d + offsetNs + (d − referenceDeviceNs) × driftPpm × 1e-6
struct ClockEstimate {
    bool valid = false;             // at least one pair seen since the last reset
    int64_t offsetNs = 0;           // rig − device at referenceDeviceNs
    int64_t referenceDeviceNs = 0;  // the newest pair's device time
    double driftPpm = 0;            // how much faster the rig clock runs than the device's
    double uncertaintyNs = 0;       // 1 sigma of the offset at referenceDeviceNs
    uint64_t pairs = 0;
    uint64_t outliers = 0;  // windows whose least-delayed pair the fit rejected
    uint64_t resets = 0;
};

// Thread-safe: a driver's I/O thread observes and maps, the sync service reads estimates.
class ClockModel {
  public:
    virtual ~ClockModel() = default;
    // One pair: the device stamped something `deviceNs` that the host had at `host` (rig
    // time). The host time is late by a transport delay that is never negative.
    virtual void observe(int64_t deviceNs, Stamp host) = 0;
    // Empty until the first pair.
    virtual std::optional<Stamp> toRig(int64_t deviceNs) const = 0;
    // The device restarted its clock (a reconnect, a reboot): forget every pair.
    virtual void reset() = 0;
    virtual ClockEstimate estimate() const = 0;
};

// Where drivers get their models: one per device clock, by a name that says which
// ("lidar/<rig name>", "camera/<rig name>", "gpio/<chip>").
class ClockProvider {
  public:
    virtual ~ClockProvider() = default;
    virtual std::shared_ptr<ClockModel> clockFor(const std::string& name) = 0;
    // The matcher of a camera exposed by the rig's hardware trigger; null when the rig
    // generates no trigger (the camera then keeps its clock model's stamps).
    virtual std::shared_ptr<ExposureMatcher> exposureMatcher() { return nullptr; }
    // The rig's camera trigger line as a simulated camera's trigger input: `onRise` is called at
    // each rising edge the line makes (the line itself, whatever becomes of the edge's record),
    // on the thread that drives the line. False where this process has no line to offer (a
    // real GPIO chip is wired to the real camera).
    virtual bool connectCameraTriggerInput(std::function<void(Stamp rise)> onRise) {
        (void)onRise;
        return false;
    }
};

}  // namespace livgm::core
